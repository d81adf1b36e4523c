// Screening against a brute-force scan of the same SGP4 trajectories: Fengyun-1C's parent body against
// every piece of its debris cloud, no filters, every 5 s, each local minimum of the distance refined by
// golden-section search. The sieve must find every approach the scan finds, at the same time and
// distance, and nothing else.
#include "cambench/astro/screening.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>

namespace cambench {
namespace {

namespace fs = std::filesystem;

const std::vector<TwoLineElementSet>& fengyun_cloud() {
  static const std::vector<TwoLineElementSet> sets =
      read_tle_file(fs::path(CAMBENCH_DATA_DIR) / "tle" / "fengyun-1c-debris.txt");
  return sets;
}

const TwoLineElementSet& fengyun_parent() {
  for (const TwoLineElementSet& tle : fengyun_cloud()) {
    if (tle.catalog_number == 25730) return tle;
  }
  throw std::runtime_error("25730 is not in the file");
}

struct Approach {
  std::int64_t catalog_number;
  double tca_s, miss_m;
};

// The oracle: distances every `step_s`, each discrete local minimum no farther than the threshold plus
// half a step's worth of the relative speed refined on the distance itself.
std::vector<Approach> brute_force(const TwoLineElementSet& primary,
                                  const std::vector<TwoLineElementSet>& others, double start_mjd2000,
                                  double duration_s, double threshold_m, double step_s) {
  const Sgp4 p(primary);
  const auto minutes = [&](const TwoLineElementSet& tle, double t) {
    return (start_mjd2000 - tle.epoch_mjd2000) * 1440.0 + t / 60.0;
  };
  const int samples = static_cast<int>(duration_s / step_s) + 1;
  std::vector<CartesianState> primary_states;
  for (int k = 0; k < samples; ++k)
    primary_states.push_back(p.state_at_minutes(minutes(primary, k * step_s)));
  std::vector<Approach> found;
  for (const TwoLineElementSet& tle : others) {
    if (tle.catalog_number == primary.catalog_number) continue;
    const Sgp4 s(tle);
    bool ok = true;
    std::vector<double> d(samples);
    for (int k = 0; k < samples && ok; ++k) {
      const Sgp4State st = s.evaluate_minutes(minutes(tle, k * step_s));
      ok = st.ok();
      d[k] = (st.teme.position_m - primary_states[k].position_m).norm();
    }
    if (!ok) continue;
    const auto distance = [&](double t) {
      return (s.state_at_minutes(minutes(tle, t)).position_m -
              p.state_at_minutes(minutes(primary, t)).position_m)
          .norm();
    };
    for (int k = 1; k + 1 < samples; ++k) {
      if (!(d[k] <= d[k - 1] && d[k] < d[k + 1]) || d[k] > threshold_m + 8000.0 * step_s) continue;
      double a = (k - 1) * step_s, b = (k + 1) * step_s;
      const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
      for (int i = 0; i < 80 && b - a > 1e-7; ++i) {
        const double x1 = b - phi * (b - a), x2 = a + phi * (b - a);
        if (distance(x1) < distance(x2)) {
          b = x2;
        } else {
          a = x1;
        }
      }
      const double tca = 0.5 * (a + b);
      if (distance(tca) <= threshold_m) found.push_back({tle.catalog_number, tca, distance(tca)});
    }
  }
  return found;
}

TEST(ScreeningTest, FindsWhatABruteForceScanFinds) {
  const TwoLineElementSet& parent = fengyun_parent();
  ScreeningOptions options;
  options.start_mjd2000 = parent.epoch_mjd2000;
  options.duration_s = 3.0 * 3600.0;
  options.threshold_m = 100e3;
  const ScreeningResult result = screen_conjunctions(parent, fengyun_cloud(), options);
  const std::vector<Approach> expected = brute_force(parent, fengyun_cloud(), options.start_mjd2000,
                                                     options.duration_s, options.threshold_m, 5.0);
  std::cout << "[ screen   ] " << result.summary.BriefReport() << "; the scan finds " << expected.size()
            << "\n";
  ASSERT_GE(expected.size(), 10u);
  EXPECT_EQ(result.summary.same_object, 1u);
  EXPECT_LT(result.summary.passed_shell_filter, fengyun_cloud().size() - 1);
  int matched = 0;
  for (const Approach& e : expected) {
    const ScreenedConjunction* match = nullptr;
    for (const ScreenedConjunction& c : result.conjunctions) {
      // Both TCAs are the distance's minimum, whose place is only as sharp as the distance is flat
      // there: d(t) ~ d + v^2 dt^2 / (2 d), so positions good to 1e-7 m fix it to sqrt(2 d 1e-7) / v
      // (1 ms for 61 km at 109 m/s). The zero of dr.dv alone, with SGP4's velocities that are not
      // its positions' derivative, was 70 ms off here.
      const double v = c.relative_speed_mps;
      const double tolerance_s = 1e-5 + std::sqrt(2.0 * e.miss_m * 1e-7) / v;
      if (c.catalog_number == e.catalog_number && std::fabs(c.tca_s - e.tca_s) < tolerance_s) match = &c;
    }
    ASSERT_NE(match, nullptr) << "missed: object " << e.catalog_number << " at " << e.tca_s << " s, "
                              << e.miss_m << " m";
    EXPECT_NEAR(match->miss_m, e.miss_m, 1e-5);
    EXPECT_NEAR(match->miss_rtn_m.norm(), match->miss_m, 1e-6 * match->miss_m + 1e-6);
    ++matched;
  }
  // Anything the sieve reports is a true minimum the scan also has (none beside).
  EXPECT_EQ(result.conjunctions.size(), expected.size());
  EXPECT_EQ(matched, static_cast<int>(expected.size()));
  for (std::size_t i = 1; i < result.conjunctions.size(); ++i) {
    EXPECT_LE(result.conjunctions[i - 1].tca_s, result.conjunctions[i].tca_s);
  }
}

// An element set repeated under another catalog number sits 0 m away all window, and dr.dv is zero
// everywhere: the pair used to give no conjunction at all. Each twin is reported once, at the
// window's start, as co-moving; a real approach of the same screening is still found.
TEST(ScreeningTest, TwinsAreTheClosestConjunctionsOfAll) {
  const TwoLineElementSet& parent = fengyun_parent();
  std::vector<TwoLineElementSet> candidates;
  for (int k = 0; k < 1000; ++k) {
    TwoLineElementSet twin = parent;
    twin.catalog_number = 90000 + k;
    candidates.push_back(twin);
  }
  ScreeningOptions options;
  options.start_mjd2000 = parent.epoch_mjd2000;
  options.duration_s = 3.0 * 3600.0;
  options.threshold_m = 100e3;
  const ScreeningResult alone = screen_conjunctions(parent, fengyun_cloud(), options);
  ASSERT_FALSE(alone.conjunctions.empty());
  candidates.insert(candidates.end(), fengyun_cloud().begin(), fengyun_cloud().end());
  const ScreeningResult result = screen_conjunctions(parent, candidates, options);
  ASSERT_EQ(result.conjunctions.size(), 1000 + alone.conjunctions.size());
  int twins = 0;
  for (const ScreenedConjunction& c : result.conjunctions) {
    if (c.catalog_number < 90000) {
      EXPECT_FALSE(c.co_moving);
      continue;
    }
    ++twins;
    EXPECT_TRUE(c.co_moving);
    EXPECT_EQ(c.tca_s, 0.0);
    EXPECT_EQ(c.miss_m, 0.0);
    EXPECT_EQ(c.relative_speed_mps, 0.0);
  }
  EXPECT_EQ(twins, 1000);
  // They are sampled once each, past the filter's three: no walk through the window.
  EXPECT_LT(result.summary.sgp4_evaluations - alone.summary.sgp4_evaluations, 1000 * 10);
}

TEST(ScreeningTest, TheResultDoesNotDependOnTheThreadCount) {
  const TwoLineElementSet& parent = fengyun_parent();
  ScreeningOptions options;
  options.start_mjd2000 = parent.epoch_mjd2000 + 0.5;
  options.duration_s = 86400.0;
  options.threshold_m = 20e3;
  const ScreeningResult one = screen_conjunctions(parent, fengyun_cloud(), options);
  options.threads = 2;
  const ScreeningResult two = screen_conjunctions(parent, fengyun_cloud(), options);
  ASSERT_EQ(one.conjunctions.size(), two.conjunctions.size());
  ASSERT_GT(one.conjunctions.size(), 0u);
  for (std::size_t i = 0; i < one.conjunctions.size(); ++i) {
    EXPECT_EQ(one.conjunctions[i].catalog_number, two.conjunctions[i].catalog_number);
    EXPECT_EQ(one.conjunctions[i].tca_s, two.conjunctions[i].tca_s);
    EXPECT_EQ(one.conjunctions[i].miss_m, two.conjunctions[i].miss_m);
  }
  EXPECT_EQ(one.summary.sgp4_evaluations, two.summary.sgp4_evaluations);
}

TEST(ScreeningTest, ObjectsSgp4CannotMoveAreNamedNotScreened) {
  // Two years after the cloud's epochs, some pieces have decayed in SGP4's model.
  const TwoLineElementSet& parent = fengyun_parent();
  ScreeningOptions options;
  options.start_mjd2000 = parent.epoch_mjd2000 + 700.0;
  options.threshold_m = 5e3;
  const ScreeningResult result = screen_conjunctions(parent, fengyun_cloud(), options);
  EXPECT_GT(result.summary.failed, 0u);
  ASSERT_EQ(result.summary.failures.size(), result.summary.failed);
  EXPECT_NE(result.summary.failures[0].find("(code "), std::string::npos) << result.summary.failures[0];
}

TEST(ScreeningTest, OptionsOutsideTheirRangesAreRefused) {
  const TwoLineElementSet& parent = fengyun_parent();
  const auto refused = [&](auto edit, const std::string& message) {
    ScreeningOptions options;
    options.start_mjd2000 = parent.epoch_mjd2000;
    edit(options);
    std::string why;
    EXPECT_FALSE(options.IsValid(&why));
    EXPECT_NE(why.find(message), std::string::npos) << why;
    EXPECT_THROW(screen_conjunctions(parent, {}, options), std::invalid_argument);
  };
  refused([](ScreeningOptions& o) { o.duration_s = 0.0; }, "duration_s");
  refused([](ScreeningOptions& o) { o.duration_s = 1e9; }, "duration_s");
  refused([](ScreeningOptions& o) { o.threshold_m = -1.0; }, "threshold_m");
  refused([](ScreeningOptions& o) { o.threshold_m = std::nan(""); }, "threshold_m");
  refused([](ScreeningOptions& o) { o.fine_step_s = 0.0; }, "fine_step_s");
  refused([](ScreeningOptions& o) { o.threads = 0; }, "threads");
  refused([](ScreeningOptions& o) { o.start_mjd2000 = 1e9; }, "start_mjd2000");
}

}  // namespace
}  // namespace cambench
