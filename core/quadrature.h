// Private: adaptive Gauss-Kronrod (7-15) integration on [a, b] with break points, global subdivision
// of the worst interval until the estimated error is below rel_tol x |integral| (QUADPACK's QAG
// strategy and error heuristic).
#pragma once

#include <functional>
#include <vector>

namespace cambench::detail {

struct QuadratureResult {
  double value = 0.0;
  double error = 0.0;
  int evaluations = 0;
  bool converged = false;
};

// One 15-point Kronrod rule with its 7-point Gauss error estimate.
QuadratureResult gauss_kronrod_15(const std::function<double(double)>& f, double a, double b);

// `breaks` are extra points inside (a, b) where f changes character; they are sorted and clipped here.
QuadratureResult integrate_adaptive(const std::function<double(double)>& f, double a, double b,
                                    std::vector<double> breaks, double rel_tol, int max_intervals = 2000);

// Gauss-Legendre, 8 points, on [a, b] (exact for polynomials of degree <= 15).
double gauss_legendre_8(const std::function<double(double)>& f, double a, double b);

}  // namespace cambench::detail
