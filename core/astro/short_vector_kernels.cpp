#include "short_vector_kernels.h"

#include <nvector/nvector_serial.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace cambench::detail {
namespace {

// NVECTOR_SERIAL rounds a == b and a == -b as a (x +- y); every other case it computes is a x + b y
// (multiplying by +-1 is exact), so these two branches make the results bitwise the same.
void linear_sum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z) {
  const sunindextype n = NV_LENGTH_S(x);
  const sunrealtype* xd = NV_DATA_S(x);
  const sunrealtype* yd = NV_DATA_S(y);
  sunrealtype* zd = NV_DATA_S(z);
  const bool unit = (a == 1.0 || a == -1.0 || b == 1.0 || b == -1.0);
  if (a == 1.0 && b == 1.0) {  // the Nordsieck history update: most calls
    for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] + yd[i];
  } else if (!unit && a == b) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] + yd[i]);
  } else if (!unit && a == -b) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] - yd[i]);
  } else {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * xd[i] + b * yd[i];
  }
}

void scale(sunrealtype c, N_Vector x, N_Vector z) {
  const sunindextype n = NV_LENGTH_S(x);
  const sunrealtype* xd = NV_DATA_S(x);
  sunrealtype* zd = NV_DATA_S(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = c * xd[i];
}

void set_constant(sunrealtype c, N_Vector z) {
  const sunindextype n = NV_LENGTH_S(z);
  sunrealtype* zd = NV_DATA_S(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = c;
}

void product(N_Vector x, N_Vector y, N_Vector z) {
  const sunindextype n = NV_LENGTH_S(x);
  const sunrealtype* xd = NV_DATA_S(x);
  const sunrealtype* yd = NV_DATA_S(y);
  sunrealtype* zd = NV_DATA_S(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] * yd[i];
}

void absolute(N_Vector x, N_Vector z) {
  const sunindextype n = NV_LENGTH_S(x);
  const sunrealtype* xd = NV_DATA_S(x);
  sunrealtype* zd = NV_DATA_S(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = std::abs(xd[i]);
}

void inverse(N_Vector x, N_Vector z) {
  const sunindextype n = NV_LENGTH_S(x);
  const sunrealtype* xd = NV_DATA_S(x);
  sunrealtype* zd = NV_DATA_S(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = 1.0 / xd[i];
}

void add_constant(N_Vector x, sunrealtype b, N_Vector z) {
  const sunindextype n = NV_LENGTH_S(x);
  const sunrealtype* xd = NV_DATA_S(x);
  sunrealtype* zd = NV_DATA_S(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] + b;
}

sunrealtype weighted_rms_norm(N_Vector x, N_Vector w) {
  const sunindextype n = NV_LENGTH_S(x);
  const sunrealtype* xd = NV_DATA_S(x);
  const sunrealtype* wd = NV_DATA_S(w);
  sunrealtype sum = 0.0;
  for (sunindextype i = 0; i < n; ++i) {
    const sunrealtype p = xd[i] * wd[i];
    sum += p * p;
  }
  return std::sqrt(sum / static_cast<sunrealtype>(n));
}

// The largest weighted RMS norm of any 6-entry block: one object's state, or one column of its
// state-transition matrix. A step passes CVODE's error test only if every object would pass it alone.
sunrealtype worst_block_rms_norm(N_Vector x, N_Vector w) {
  constexpr sunindextype kBlock = 6;
  const sunindextype n = NV_LENGTH_S(x);
  const sunrealtype* xd = NV_DATA_S(x);
  const sunrealtype* wd = NV_DATA_S(w);
  sunrealtype worst = 0.0;
  for (sunindextype start = 0; start < n; start += kBlock) {
    sunrealtype sum = 0.0;
    for (sunindextype i = start; i < start + kBlock; ++i) {
      const sunrealtype p = xd[i] * wd[i];
      sum += p * p;
    }
    worst = std::max(worst, sum);
  }
  return std::sqrt(worst / static_cast<sunrealtype>(kBlock));
}

// A clone whose data starts on a cache line, so that the vector loops above never split a load or a
// store across two lines (malloc aligns to 16 bytes). N_VDestroy_Serial frees it with free(), which
// aligned_alloc's memory allows.
N_Vector clone_aligned(N_Vector w) {
  N_Vector v = N_VCloneEmpty_Serial(w);
  if (v == nullptr) return nullptr;
  constexpr std::size_t kLine = 64;
  const std::size_t bytes = static_cast<std::size_t>(NV_LENGTH_S(w)) * sizeof(sunrealtype);
  auto* data = static_cast<sunrealtype*>(std::aligned_alloc(kLine, (bytes + kLine - 1) / kLine * kLine));
  if (data == nullptr && bytes > 0) {
    N_VDestroy_Serial(v);
    return nullptr;
  }
  NV_DATA_S(v) = data;
  NV_OWN_DATA_S(v) = SUNTRUE;
  return v;
}

}  // namespace

void use_short_vector_kernels(N_Vector v) {
  v->ops->nvclone = clone_aligned;
  v->ops->nvlinearsum = linear_sum;
  v->ops->nvscale = scale;
  v->ops->nvconst = set_constant;
  v->ops->nvprod = product;
  v->ops->nvabs = absolute;
  v->ops->nvinv = inverse;
  v->ops->nvaddconst = add_constant;
  v->ops->nvwrmsnorm = weighted_rms_norm;
}

void use_worst_block_norm(N_Vector v) { v->ops->nvwrmsnorm = worst_block_rms_norm; }

}  // namespace cambench::detail
