#include "cambench/astro/frames.h"

#include <stdexcept>

namespace cambench {

Mat3 rtn_basis(const Vec3& r, const Vec3& v) {
  const Vec3 h = r.cross(v);
  const double rn = r.norm(), hn = h.norm();
  if (!(rn > 0.0) || !(hn > 0.0) || !std::isfinite(hn)) {
    throw std::invalid_argument("RTN frame undefined: position is zero or parallel to velocity");
  }
  Mat3 m;
  m.col(0) = r / rn;
  m.col(2) = h / hn;
  m.col(1) = m.col(2).cross(m.col(0));
  return m;
}

}  // namespace cambench
