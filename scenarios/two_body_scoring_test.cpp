// An episode on two-body scenarios scores what Kepler's solution says, to the millimetre in
// miss distance and 1e-6 relative in Pc, against a closest-approach computation of this file's own:
// the trajectories through the elements (kepler_propagate, not the closed form the propagator uses),
// a fixed 10 s scan for the sign changes of dr.dv and bisection, on generated scenarios whose debris
// miss by tens to hundreds of metres (not direct hits, whose Pc depends on the radii alone).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "cambench/astro/kepler.h"
#include "cambench/env/environment.h"
#include "cambench/scenarios/generator.h"

namespace cambench {
namespace {

struct Approach {
  double tca_s, miss_m;
  CartesianState primary, secondary;
};

// Every local minimum of the distance between objects 0 and k over [0, end_s].
std::vector<Approach> kepler_minima(const Scenario& s, std::size_t k, double end_s) {
  const double mu = s.mu_m3ps2;
  const auto states = [&](double t) {
    return std::pair{kepler_propagate(s.objects[0].state, mu, t),
                     kepler_propagate(s.objects[k].state, mu, t)};
  };
  const auto range_rate = [&](double t) {
    const auto [p, d] = states(t);
    return (d.position_m - p.position_m).dot(d.velocity_mps - p.velocity_mps);
  };
  std::vector<Approach> out;
  constexpr double kScanS = 10.0;
  double t0 = 0.0, g0 = range_rate(0.0);
  while (t0 < end_s) {
    const double t1 = std::min(end_s, t0 + kScanS);
    const double g1 = range_rate(t1);
    if (g0 < 0.0 && g1 >= 0.0) {
      double lo = t0, hi = t1;
      for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (lo + hi);
        (range_rate(mid) < 0.0 ? lo : hi) = mid;
      }
      const double tca = 0.5 * (lo + hi);
      const auto [p, d] = states(tca);
      out.push_back({tca, (d.position_m - p.position_m).norm(), p, d});
    }
    t0 = t1;
    g0 = g1;
  }
  return out;
}

struct Errors {
  double worst_miss_m = 0.0, worst_pc_relative = 0.0;
  int conjunctions = 0, between_50_and_800_m = 0;
};

Errors score_against_kepler(const std::vector<Scenario>& bank, const EnvironmentOptions& options) {
  Errors e;
  Environment env(options);
  for (const Scenario& s : bank) {
    env.reset(s, 1);
    Action coast;
    coast.wait_s = -1.0;  // no decision: to the window's end (and its margin)
    env.step(coast);
    const EpisodeOutcome& outcome = env.outcome();
    std::vector<double> pcs;
    std::vector<const Approach*> expected;
    std::vector<std::vector<Approach>> minima(s.objects.size());
    for (std::size_t k = 1; k < s.objects.size(); ++k) {
      minima[k] = kepler_minima(s, k, s.duration_s + options.end_margin_s);
      for (const Approach& a : minima[k]) {
        if (a.miss_m >= options.screening_distance_m) continue;
        expected.push_back(&a);
        const double hbr_m = s.objects[0].radius_m + s.objects[k].radius_m;
        pcs.push_back(options.pc
                          .evaluate(a.primary, Mat3::Zero(), s.objects[0].radius_m, a.secondary, Mat3::Zero(),
                                    s.objects[k].radius_m, hbr_m)
                          .pc);
        e.between_50_and_800_m += a.miss_m >= 50.0 && a.miss_m <= 800.0;
      }
    }
    EXPECT_EQ(outcome.conjunctions.size(), expected.size()) << s.id;
    for (const ScoredConjunction& c : outcome.conjunctions) {
      // The Kepler minimum of the same debris nearest in time.
      const auto& candidates = minima[static_cast<std::size_t>(c.debris) + 1];
      const auto nearest =
          std::min_element(candidates.begin(), candidates.end(), [&](const auto& a, const auto& b) {
            return std::abs(a.tca_s - c.tca_s) < std::abs(b.tca_s - c.tca_s);
          });
      if (nearest == candidates.end()) {
        ADD_FAILURE() << s.id << ": debris " << c.debris << " has no Kepler minimum";
        continue;
      }
      EXPECT_NEAR(nearest->tca_s, c.tca_s, 1e-3) << s.id;
      e.worst_miss_m = std::max(e.worst_miss_m, std::abs(nearest->miss_m - c.miss_m));
      ++e.conjunctions;
    }
    const double expected_pc = combine_probabilities(pcs);
    if (expected_pc > 0.0)
      e.worst_pc_relative = std::max(e.worst_pc_relative, std::abs(outcome.pc_total / expected_pc - 1.0));
  }
  return e;
}

std::vector<Scenario> space_navigator_like_bank() {
  GeneratorOptions o;
  o.set("force_model", "two-body");
  o.set("surface_impacts", "0");  // Space Navigator's point-mass Earth
  o.set("pos_sigma_m", "300");    // misses of tens to hundreds of metres
  o.set("n_debris", "4");
  return generate_bank(o, 20, 24);
}

TEST(TwoBodyScoringTest, MissesToTheMillimetreAndPcTo1e6) {
  const std::vector<Scenario> bank = space_navigator_like_bank();
  const EnvironmentOptions options = EnvironmentOptions::preset_by_name("space-navigator");
  const Errors closed_form = score_against_kepler(bank, options);
  EXPECT_GE(closed_form.between_50_and_800_m, 30);
  EXPECT_LT(closed_form.worst_miss_m, 1e-3);
  EXPECT_LT(closed_form.worst_pc_relative, 1e-6);
  // What CVODE gives at the preset's rtol (1e-12), for docs/propagation.md: not asserted.
  EnvironmentOptions cvode = options;
  cvode.set("two_body", "cvode");
  const Errors numerical = score_against_kepler(bank, cvode);
  std::printf(
      "%d conjunctions (%d with misses of 50-800 m); worst miss error %.3g m, Pc %.3g relative in "
      "closed form; %.3g m and %.3g with CVODE at rtol 1e-12\n",
      closed_form.conjunctions, closed_form.between_50_and_800_m, closed_form.worst_miss_m,
      closed_form.worst_pc_relative, numerical.worst_miss_m, numerical.worst_pc_relative);
}

}  // namespace
}  // namespace cambench
