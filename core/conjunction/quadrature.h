// Private: adaptive Gauss-Kronrod (7-15) integration on [a, b] with break points, global subdivision
// of the worst interval until the estimated error is below rel_tol x |integral| (QUADPACK's QAG
// strategy and error heuristic). Templates, so that the integrand inlines.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace cambench::detail {

struct QuadratureResult {
  double value = 0.0;
  double error = 0.0;
  int evaluations = 0;
  bool converged = false;
};

// Kronrod nodes (descending, the last is 0) and weights; Gauss weights for the odd-indexed nodes.
inline constexpr double kKronrodNodes[8] = {
    0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
    0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
    0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
    0.207784955007898467600689403773245, 0.0};
inline constexpr double kKronrodWeights[8] = {
    0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
    0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
    0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
    0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
inline constexpr double kGaussWeights[4] = {
    0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
    0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

// The 15-point Kronrod rule with its 7-point Gauss error estimate from the integrand's values on an
// interval of half-width `half`: at its centre, and at centre -/+ half x_j in left[j] / right[j].
inline QuadratureResult gauss_kronrod_15_from_values(double f_centre, const double (&left)[7],
                                                     const double (&right)[7], double half) {
  double kronrod = f_centre * kKronrodWeights[7];
  double gauss = f_centre * kGaussWeights[3];
  double abs_sum = std::abs(kronrod);
  for (int j = 0; j < 7; ++j) {
    kronrod += kKronrodWeights[j] * (left[j] + right[j]);
    abs_sum += kKronrodWeights[j] * (std::abs(left[j]) + std::abs(right[j]));
    if (j % 2 == 1) gauss += kGaussWeights[j / 2] * (left[j] + right[j]);
  }
  // QUADPACK's error heuristic: |K15 - G7| scaled by the integrand's variation about its mean.
  const double mean = 0.5 * kronrod;
  double variation = kKronrodWeights[7] * std::abs(f_centre - mean);
  for (int j = 0; j < 7; ++j) {
    variation += kKronrodWeights[j] * (std::abs(left[j] - mean) + std::abs(right[j] - mean));
  }
  QuadratureResult r;
  r.value = kronrod * half;
  r.evaluations = 15;
  double error = std::abs((kronrod - gauss) * half);
  const double res_variation = variation * std::abs(half);
  const double res_abs = abs_sum * std::abs(half);
  if (res_variation != 0.0 && error != 0.0) {
    const double ratio = 200.0 * error / res_variation;
    error = res_variation * std::min(1.0, ratio * std::sqrt(ratio));  // ratio^1.5 without std::pow
  }
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  if (res_abs > std::numeric_limits<double>::min() / (50.0 * kEps))
    error = std::max(50.0 * kEps * res_abs, error);
  r.error = error;
  return r;
}

// The nodes of gauss_kronrod_15 on [a, b], centre first, then centre -/+ half x_j.
inline void gauss_kronrod_15_nodes(double a, double b, double* centre, double (&left)[7],
                                   double (&right)[7]) {
  *centre = 0.5 * (a + b);
  const double half = 0.5 * (b - a);
  for (int j = 0; j < 7; ++j) {
    const double dx = half * kKronrodNodes[j];
    left[j] = *centre - dx;
    right[j] = *centre + dx;
  }
}

// One 15-point Kronrod rule with its 7-point Gauss error estimate.
template <class F>
QuadratureResult gauss_kronrod_15(const F& f, double a, double b) {
  double centre, left[7], right[7];
  gauss_kronrod_15_nodes(a, b, &centre, left, right);
  const double f_centre = f(centre);
  for (int j = 0; j < 7; ++j) {
    left[j] = f(left[j]);
    right[j] = f(right[j]);
  }
  return gauss_kronrod_15_from_values(f_centre, left, right, 0.5 * (b - a));
}

// `breaks` are extra points inside (a, b) where f changes character; they are sorted and clipped here.
// Nodes never sit on an interval's ends, so a feature must have an interval of its own to be seen.
template <class F>
QuadratureResult integrate_adaptive(const F& f, double a, double b, std::vector<double> breaks,
                                    double rel_tol, int max_intervals = 2000) {
  struct Interval {
    double a, b, value, error;
  };
  breaks.push_back(a);
  breaks.push_back(b);
  for (double& x : breaks) x = std::clamp(x, a, b);
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());

  std::vector<Interval> intervals;
  QuadratureResult total;
  for (std::size_t k = 0; k + 1 < breaks.size(); ++k) {
    const QuadratureResult piece = gauss_kronrod_15(f, breaks[k], breaks[k + 1]);
    intervals.push_back({breaks[k], breaks[k + 1], piece.value, piece.error});
    total.evaluations += piece.evaluations;
  }
  while (true) {
    double value = 0.0, error = 0.0;
    for (const Interval& iv : intervals) {
      value += iv.value;
      error += iv.error;
    }
    total.value = value;
    total.error = error;
    if (error <= rel_tol * std::abs(value) || error == 0.0) {
      total.converged = true;
      return total;
    }
    if (static_cast<int>(intervals.size()) >= max_intervals) return total;
    auto worst = std::max_element(intervals.begin(), intervals.end(),
                                  [](const Interval& x, const Interval& y) { return x.error < y.error; });
    const double mid = 0.5 * (worst->a + worst->b);
    if (!(mid > worst->a && mid < worst->b)) return total;  // cannot split further
    const QuadratureResult left = gauss_kronrod_15(f, worst->a, mid);
    const QuadratureResult right = gauss_kronrod_15(f, mid, worst->b);
    total.evaluations += 30;
    const Interval right_interval{mid, worst->b, right.value, right.error};
    *worst = {worst->a, mid, left.value, left.error};
    intervals.push_back(right_interval);
  }
}

}  // namespace cambench::detail
