#include "cambench/astro/screening.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "cambench/base/parallel.h"

namespace cambench {
namespace {

constexpr double kMuWgs72 = 398600.8e9;  // m^3/s^2, SGP4's
constexpr double kMaxWindowS = 30.0 * 86400.0;
// Below this relative speed two objects within the threshold move together (SGP4 gives identical
// sets identical states; analyst duplicates a few mm/s apart still have a minimum to find).
constexpr double kCoMovingSpeedMps = 1e-3;

// One object over the window: where SGP4 puts it relative to its own epoch.
struct Track {
  Sgp4 sgp4;
  double start_min;  // the window's start in minutes from the set's epoch

  Sgp4State at(double t_s, long* evaluations) const {
    ++*evaluations;
    return sgp4.evaluate_minutes(start_min + t_s / 60.0);
  }
};

// The radii an object can reach in the window and a bound on its speed.
struct Shell {
  double r_low_m = 0.0, r_high_m = 0.0, speed_bound_mps = 0.0;
};

// From the osculating orbits at the window's start, middle and end: their perigee and apogee radii
// (SGP4's short-period terms move the radius by about 10 km in LEO, drag lowers it over the window;
// the filter's margin covers the first, the three samples the second) and perigee speeds.
std::optional<Shell> shell_over_window(const Track& track, double duration_s, long* evaluations, int* error,
                                       double* failed_at_s) {
  Shell shell{std::numeric_limits<double>::infinity(), 0.0, 0.0};
  for (const double t : {0.0, 0.5 * duration_s, duration_s}) {
    const Sgp4State s = track.at(t, evaluations);
    if (!s.ok()) {
      *error = s.error_code;
      *failed_at_s = t;
      return std::nullopt;
    }
    const double r = s.teme.position_m.norm();
    const double v = s.teme.velocity_mps.norm();
    const double energy = 0.5 * v * v - kMuWgs72 / r;
    const double h = s.teme.position_m.cross(s.teme.velocity_mps).norm();
    const double e = std::sqrt(std::max(0.0, 1.0 + 2.0 * energy * h * h / (kMuWgs72 * kMuWgs72)));
    const double perigee = h * h / (kMuWgs72 * (1.0 + e));
    const double apogee = energy < 0.0 && e < 1.0 ? -kMuWgs72 / (2.0 * energy) * (1.0 + e)
                                                  : std::numeric_limits<double>::infinity();
    shell.r_low_m = std::min({shell.r_low_m, perigee, r});
    shell.r_high_m = std::max({shell.r_high_m, apogee, r});
    // Vis-viva at perigee: the orbit's highest speed.
    shell.speed_bound_mps = std::max(shell.speed_bound_mps, std::sqrt(2.0 * (energy + kMuWgs72 / perigee)));
  }
  // SGP4's periodic terms change the speed by parts in a thousand: a 2 % margin and 50 m/s.
  shell.speed_bound_mps = 1.02 * shell.speed_bound_mps + 50.0;
  return shell;
}

struct PairSample {
  Sgp4State primary, secondary;
  Vec3 dr = Vec3::Zero(), dv = Vec3::Zero();
  double distance_m = 0.0, g = 0.0;  // g = dr.dv, the closest-approach switching function
};

class PairWalk {
 public:
  PairWalk(const Track& primary, const Track& secondary, double vmax, const ScreeningOptions& options)
      : primary_(primary), secondary_(secondary), vmax_(vmax), options_(options) {}

  long evaluations = 0;
  bool came_close = false;
  int error = 0;

  // The closest approaches within the threshold, in time order; stops at an SGP4 failure (error set).
  std::vector<ScreenedConjunction> run() {
    std::vector<ScreenedConjunction> found;
    const double end_s = options_.duration_s;
    const double h = options_.fine_step_s;
    const double threshold = options_.threshold_m;
    double t = 0.0;
    std::optional<PairSample> now = sample(t);
    if (!now) return found;
    bool previous_close = false;
    double previous_t = 0.0, previous_g = 0.0;
    for (;;) {
      const bool close = now->distance_m - threshold <= vmax_ * h;
      came_close = came_close || close;
      // Objects that move together within the threshold (an element set repeated under another
      // number) have dr.dv = 0 throughout, so no rising zero: the most dangerous pair of all is
      // reported at the first sample where it is seen, and not walked further.
      if (now->distance_m <= threshold && now->dv.norm() <= kCoMovingSpeedMps) {
        found.push_back(conjunction_at(t, *now, true));
        return found;
      }
      // A rising zero of g between two fine samples is a local minimum of the distance. Across a
      // coarse step the distance stayed above the threshold by construction.
      if (previous_close && previous_g < 0.0 && now->g >= 0.0) {
        const std::optional<ScreenedConjunction> c = refine(previous_t, previous_g, t, now->g);
        if (error != 0) return found;
        if (c && c->miss_m <= threshold) found.push_back(*c);
      }
      if (t >= end_s) break;
      const double step = close ? h : (now->distance_m - threshold) / vmax_;
      previous_close = close;
      previous_t = t;
      previous_g = now->g;
      t = std::min(end_s, t + step);
      now = sample(t);
      if (!now) return found;
    }
    return found;
  }

 private:
  std::optional<PairSample> sample(double t) {
    PairSample s;
    s.primary = primary_.at(t, &evaluations);
    s.secondary = secondary_.at(t, &evaluations);
    if (!s.primary.ok() || !s.secondary.ok()) {
      error = s.secondary.ok() ? -s.primary.error_code : s.secondary.error_code;
      return std::nullopt;
    }
    s.dr = s.secondary.teme.position_m - s.primary.teme.position_m;
    s.dv = s.secondary.teme.velocity_mps - s.primary.teme.velocity_mps;
    s.distance_m = s.dr.norm();
    s.g = s.dr.dot(s.dv);
    return s;
  }

  // The zero of g in [a, b] (g(a) < 0 <= g(b)) to 1 us, then the distance's minimum near it.
  std::optional<ScreenedConjunction> refine(double a, double ga, double b, double gb) {
    double speed_mps = 0.0;  // at the last sample of g, the zero's
    const auto g = [&](double t) -> std::optional<double> {
      const std::optional<PairSample> at = sample(t);
      if (!at) return std::nullopt;
      speed_mps = at->dv.norm();
      return at->g;
    };
    const std::optional<double> zero = bracketed_zero(a, ga, b, gb, g);
    if (!zero) return std::nullopt;
    const std::optional<double> tca = distance_minimum_near(*zero, speed_mps);
    if (!tca) return std::nullopt;
    const std::optional<PairSample> at = sample(*tca);
    if (!at) return std::nullopt;
    return conjunction_at(*tca, *at, false);
  }

  // The zero of f between a < b, where f has opposite signs, to 1 us by the Illinois variant of
  // regula falsi; none when a sample fails. Used for g and for the distance's slope alike.
  template <typename F>
  static std::optional<double> bracketed_zero(double a, double fa, double b, double fb, const F& f) {
    double c = b;
    int side = 0;
    for (int iteration = 0; iteration < 100; ++iteration) {
      const double previous_c = c;
      c = (a * fb - b * fa) / (fb - fa);
      if (!(c > a && c < b)) c = 0.5 * (a + b);
      const std::optional<double> fc = f(c);
      if (!fc) return std::nullopt;
      if ((*fc < 0.0) == (fa < 0.0)) {
        a = c;
        fa = *fc;
        if (side == -1) fb *= 0.5;
        side = -1;
      } else {
        b = c;
        fb = *fc;
        if (side == +1) fa *= 0.5;
        side = +1;
      }
      if (std::fabs(c - previous_c) < 1e-6 || b - a < 1e-6 || *fc == 0.0) break;
    }
    return c;
  }

  // SGP4's velocities are not exactly the derivative of its positions (up to 0.3 m/s on the Fengyun
  // cloud), so the zero of dr.dv lies up to d dv_error / v^2 from the distance's minimum: for slow,
  // distant pairs by a tenth of a second. The TCA is moved to the minimum of the positions' distance:
  // the zero of s(t) = |dr(t + e)|^2 - |dr(t - e)|^2 (e = 50 ms, the distance's slope in a symmetric
  // difference, exact for a parabola), bracketed outward from the zero of g, then found to 1 us.
  std::optional<double> distance_minimum_near(double t0, double speed_mps) {
    constexpr double e = 0.05;
    const auto slope = [&](double t) -> std::optional<double> {
      const std::optional<PairSample> after = sample(t + e), before = sample(t - e);
      if (!after || !before) return std::nullopt;
      return after->dr.squaredNorm() - before->dr.squaredNorm();
    };
    // Searched within two fine steps of t0 and inside the window: beyond, the zero of g stands.
    const double low = std::max(e, t0 - 2.0 * options_.fine_step_s);
    const double high = std::min(options_.duration_s - e, t0 + 2.0 * options_.fine_step_s);
    if (!(t0 > low && t0 < high)) return t0;
    const std::optional<double> s0 = slope(t0);
    if (!s0) return std::nullopt;
    if (*s0 == 0.0) return t0;
    // The minimum lies after t0 where the distance still falls there (s < 0), before it otherwise;
    // the first step is about the offset SGP4's velocities give (d 0.3 m/s / v^2 at 10 km).
    const double direction = *s0 < 0.0 ? 1.0 : -1.0;
    double a = t0, sa = *s0;
    double step = std::clamp(3e3 / std::max(speed_mps * speed_mps, 1e-6), 1e-4, 1.0);
    for (;;) {
      const double b = std::clamp(t0 + direction * step, low, high);
      const std::optional<double> sb = slope(b);
      if (!sb) return std::nullopt;
      if (*sb == 0.0) return b;
      if ((*sb < 0.0) != (sa < 0.0))
        return direction > 0.0 ? bracketed_zero(a, sa, b, *sb, slope) : bracketed_zero(b, *sb, a, sa, slope);
      if (b == low || b == high) return t0;
      a = b;
      sa = *sb;
      step *= 2.0;
    }
  }

  static ScreenedConjunction conjunction_at(double t, const PairSample& at, bool co_moving) {
    ScreenedConjunction conjunction;
    conjunction.tca_s = t;
    conjunction.miss_m = at.distance_m;
    conjunction.relative_speed_mps = at.dv.norm();
    conjunction.co_moving = co_moving;
    const Vec3& r = at.primary.teme.position_m;
    const Vec3 radial = r.normalized();
    const Vec3 cross_track = r.cross(at.primary.teme.velocity_mps).normalized();
    const Vec3 in_track = cross_track.cross(radial);
    // + 0: a twin's zero offset written as 0, never -0.
    conjunction.miss_rtn_m =
        Vec3(at.dr.dot(radial), at.dr.dot(in_track), at.dr.dot(cross_track)) + Vec3::Zero();
    conjunction.protected_teme = at.primary.teme;
    conjunction.secondary_teme = at.secondary.teme;
    return conjunction;
  }

  const Track& primary_;
  const Track& secondary_;
  double vmax_;
  const ScreeningOptions& options_;
};

std::string label(const TwoLineElementSet& tle) {
  std::string s = std::to_string(tle.catalog_number);
  if (!tle.name.empty()) s += " (" + tle.name + ")";
  return s;
}

}  // namespace

bool ScreeningOptions::IsValid(std::string* error) const {
  const auto fail = [error](const std::string& what) {
    if (error != nullptr) *error = what;
    return false;
  };
  if (!std::isfinite(start_mjd2000) || std::fabs(start_mjd2000) > 36525.0)
    return fail("start_mjd2000 must be a time within a century of 2000");
  if (!(duration_s > 0.0 && duration_s <= kMaxWindowS)) return fail("duration_s must be in (0, 30 days]");
  if (!(threshold_m > 0.0 && threshold_m <= 1e7)) return fail("threshold_m must be in (0, 1e7] m");
  if (!(fine_step_s >= 0.1 && fine_step_s <= 60.0)) return fail("fine_step_s must be in [0.1, 60] s");
  if (!(shell_margin_m >= 0.0 && shell_margin_m <= 1e7)) return fail("shell_margin_m must be in [0, 1e7] m");
  if (threads < 1 || threads > 256) return fail("threads must be in [1, 256]");
  return true;
}

std::string ScreeningSummary::BriefReport() const {
  std::ostringstream out;
  out << candidates << " candidates: " << same_object << " the protected object itself, " << failed
      << " not propagable in the window, " << passed_shell_filter << " past the apogee/perigee filter, "
      << pairs_with_close_time << " within reach in time, " << conjunctions << " conjunctions ("
      << sgp4_evaluations << " SGP4 evaluations)";
  return out.str();
}

ScreeningResult screen_conjunctions(const TwoLineElementSet& protected_object,
                                    const std::vector<TwoLineElementSet>& candidates,
                                    const ScreeningOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("screening: " + why);
  const auto start_min = [&](const TwoLineElementSet& tle) {
    return (options.start_mjd2000 - tle.epoch_mjd2000) * 1440.0;
  };
  const Track primary{Sgp4(protected_object, options.mode), start_min(protected_object)};
  long primary_evaluations = 0;
  int primary_error = 0;
  double primary_failed_at_s = 0.0;
  const std::optional<Shell> primary_shell = shell_over_window(
      primary, options.duration_s, &primary_evaluations, &primary_error, &primary_failed_at_s);
  if (!primary_shell) throw primary.sgp4.error(primary_error, primary.start_min + primary_failed_at_s / 60.0);

  // One slot per candidate, filled by whichever thread screens it: the result is in candidate order.
  struct Outcome {
    enum Kind { kSame, kFailed, kFarShell, kScreened } kind = kScreened;
    bool came_close = false;
    long evaluations = 0;
    std::string failure;
    std::vector<ScreenedConjunction> conjunctions;
  };
  std::vector<Outcome> outcomes(candidates.size());
  parallel_for(candidates.size(), options.threads, [&](std::size_t k) {
    const TwoLineElementSet& tle = candidates[k];
    Outcome& out = outcomes[k];
    if (tle.catalog_number == protected_object.catalog_number) {
      out.kind = Outcome::kSame;
      return;
    }
    const Track secondary{Sgp4(tle, options.mode), start_min(tle)};
    int error = 0;
    double failed_at_s = 0.0;
    const std::optional<Shell> shell =
        shell_over_window(secondary, options.duration_s, &out.evaluations, &error, &failed_at_s);
    if (!shell) {
      out.kind = Outcome::kFailed;
      out.failure = label(tle) + ": " + sgp4_error_meaning(error) + " (code " + std::to_string(error) + ")";
      return;
    }
    const double reach = options.threshold_m + options.shell_margin_m;
    if (shell->r_low_m - primary_shell->r_high_m > reach ||
        primary_shell->r_low_m - shell->r_high_m > reach) {
      out.kind = Outcome::kFarShell;
      return;
    }
    PairWalk walk(primary, secondary, shell->speed_bound_mps + primary_shell->speed_bound_mps, options);
    out.conjunctions = walk.run();
    out.evaluations += walk.evaluations;
    out.came_close = walk.came_close;
    if (walk.error != 0) {
      out.kind = Outcome::kFailed;
      const int code = walk.error < 0 ? -walk.error : walk.error;
      out.failure = label(tle) + ": " + sgp4_error_meaning(code) + " (code " + std::to_string(code) +
                    (walk.error < 0 ? ", the protected object's" : "") + ")";
      out.conjunctions.clear();
    }
    for (ScreenedConjunction& c : out.conjunctions) {
      c.candidate = k;
      c.catalog_number = tle.catalog_number;
      c.tca_mjd2000 = options.start_mjd2000 + c.tca_s / 86400.0;
    }
  });

  ScreeningResult result;
  ScreeningSummary& summary = result.summary;
  summary.candidates = candidates.size();
  summary.sgp4_evaluations = primary_evaluations;
  for (Outcome& out : outcomes) {
    summary.sgp4_evaluations += out.evaluations;
    switch (out.kind) {
      case Outcome::kSame:
        ++summary.same_object;
        break;
      case Outcome::kFailed:
        ++summary.failed;
        summary.failures.push_back(out.failure);
        break;
      case Outcome::kFarShell:
        break;
      case Outcome::kScreened:
        ++summary.passed_shell_filter;
        summary.pairs_with_close_time += out.came_close ? 1 : 0;
        for (const ScreenedConjunction& c : out.conjunctions) result.conjunctions.push_back(c);
        break;
    }
  }
  std::stable_sort(result.conjunctions.begin(), result.conjunctions.end(),
                   [](const ScreenedConjunction& a, const ScreenedConjunction& b) {
                     return a.tca_s != b.tca_s ? a.tca_s < b.tca_s : a.catalog_number < b.catalog_number;
                   });
  summary.conjunctions = result.conjunctions.size();
  return result;
}

}  // namespace cambench
