// Scenarios built from a screening of real element sets: under the scenario's own dynamics every
// debris meets the protected object at its screened TCA with SGP4's relative state, and the bank keeps
// the element sets as provenance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>

#include "cambench/astro/force_model.h"
#include "cambench/astro/propagator.h"
#include "cambench/astro/screening.h"
#include "cambench/env/environment.h"
#include "cambench/scenarios/importers.h"
#include "cambench/scenarios/scenario.h"

namespace cambench {
namespace {

namespace fs = std::filesystem;

struct Screened {
  TwoLineElementSet parent;
  std::vector<TwoLineElementSet> cloud;
  ScreeningResult result;
};

// Fengyun-1C's parent body against its cloud over 6 h, approaches within 30 km.
const Screened& screened() {
  static const Screened s = [] {
    Screened out;
    out.cloud = read_tle_file(fs::path(CAMBENCH_DATA_DIR) / "tle" / "fengyun-1c-debris.txt");
    for (const TwoLineElementSet& tle : out.cloud) {
      if (tle.catalog_number == 25730) out.parent = tle;
    }
    ScreeningOptions options;
    options.start_mjd2000 = out.parent.epoch_mjd2000;
    options.duration_s = 6.0 * 3600.0;
    options.threshold_m = 30e3;
    out.result = screen_conjunctions(out.parent, out.cloud, options);
    return out;
  }();
  return s;
}

std::vector<Scenario> imported(const TleImportOptions& options = {}) {
  const Screened& s = screened();
  const std::vector<std::string> files(s.cloud.size(), "fengyun-1c-debris.txt");
  return scenarios_from_screening(s.parent, "fengyun-1c-debris.txt", s.cloud, files, s.result.conjunctions,
                                  Sgp4Mode::kImproved, options);
}

TEST(TleImportTest, EveryEncounterKeepsSgp4sGeometryUnderTheScenariosDynamics) {
  const Screened& s = screened();
  ASSERT_GE(s.result.conjunctions.size(), 3u);
  const std::vector<Scenario> bank = imported();
  ASSERT_EQ(bank.size(), s.result.conjunctions.size());
  int encounters = 0;
  for (std::size_t k = 0; k < bank.size(); ++k) {
    const Scenario& scenario = bank[k];
    const ScreenedConjunction& centre = s.result.conjunctions[k];
    SCOPED_TRACE(scenario.id);
    EXPECT_EQ(scenario.source.kind, "tle");
    EXPECT_EQ(scenario.source.element_sets.size(), scenario.objects.size());
    EXPECT_EQ(scenario.source.element_sets[0].first, s.parent.line1);
    EXPECT_EQ(scenario.constants, "wgs72");
    EXPECT_DOUBLE_EQ(scenario.duration_s, 2.0 * 86400.0);
    // The protected object starts where SGP4 puts it at the window's start.
    const CartesianState start = Sgp4(s.parent).state_at_mjd2000(scenario.epoch_mjd2000);
    EXPECT_LT((scenario.objects[0].state.position_m - start.position_m).norm(), 1e-6);
    // Each debris, moved with the protected object by the scenario's force model, has SGP4's relative
    // state at its TCA, and the propagator's closest approach is that TCA and miss.
    Constants constants = constants_by_name(scenario.constants);
    const ForceModel model = ForceModel::parse(scenario.force_model, constants);
    std::vector<CartesianState> states;
    for (const ScenarioObject& o : scenario.objects) states.push_back(o.state);
    for (std::size_t j = 1; j < scenario.objects.size(); ++j) {
      const double tca_s = *scenario.objects[j].nominal_tca_s;
      const ScreenedConjunction* c = nullptr;
      for (const ScreenedConjunction& x : s.result.conjunctions) {
        if (std::fabs((x.tca_mjd2000 - scenario.epoch_mjd2000) * 86400.0 - tca_s) < 1e-6 &&
            scenario.source.element_sets[j].first == s.cloud[x.candidate].line1)
          c = &x;
      }
      ASSERT_NE(c, nullptr);
      Propagator pair(model, 0.0, {states[0], states[j]});
      pair.watch_closest_approaches(0);
      const std::vector<ClosestApproach> approaches = pair.propagate_to(tca_s + 60.0);
      const ClosestApproach* at = nullptr;
      for (const ClosestApproach& a : approaches) {
        if (std::fabs(a.tca_s - tca_s) < 1.0) at = &a;
      }
      ASSERT_NE(at, nullptr) << "no closest approach near " << tca_s;
      // The same relative state at the TCA; around it the two dynamics bend the relative path a little
      // differently and SGP4's TCA is the zero of dr.dv with its own velocities: the minima agree to
      // parts in 1e5 (3 cm at 20 km here).
      EXPECT_NEAR(at->miss_m, c->miss_m, 1e-5 * c->miss_m + 1e-3);
      EXPECT_NEAR(at->relative_speed_mps, c->relative_speed_mps, 1e-3);
      ++encounters;
    }
    EXPECT_DOUBLE_EQ(
        *scenario
             .objects[1 +
                      [&] {
                        std::size_t i = 0;
                        for (std::size_t j = 1; j < scenario.objects.size(); ++j) {
                          if (scenario.source.element_sets[j].first == s.cloud[centre.candidate].line1)
                            i = j - 1;
                        }
                        return i;
                      }()]
             .nominal_tca_s,
        86400.0);
  }
  EXPECT_GE(encounters, static_cast<int>(bank.size()));
}

TEST(TleImportTest, TheBankKeepsTheElementSetsAndRefusesTamperedOnes) {
  const std::vector<Scenario> bank = imported();
  const std::string text = bank_text(bank);
  const std::vector<Scenario> back = parse_bank(text, "bank.jsonl");
  ASSERT_EQ(back.size(), bank.size());
  EXPECT_EQ(back[0].source.element_sets, bank[0].source.element_sets);
  EXPECT_EQ(bank_text(back), text);
  EXPECT_NE(text.find("\"frame\":\"TEME of the window's start\""), std::string::npos);

  const std::string line = text.substr(0, text.find('\n'));
  const auto refused = [&](const std::string& from, const std::string& to, const std::string& message) {
    std::string edited = line;
    const std::size_t at = edited.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    edited.replace(at, from.size(), to);
    try {
      (void)parse_bank(edited, "bank.jsonl");
      ADD_FAILURE() << "accepted: " << to;
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  };
  const std::string& line1 = bank[0].source.element_sets[0].first;
  std::string corrupted = line1;
  corrupted[30] = corrupted[30] == '1' ? '2' : '1';
  refused(line1, corrupted, "source.element_sets[0]");
  refused("\"epoch_utc\":\"2021", "\"epoch_utc\":\"2020", "source.element_sets[0].epoch_utc: disagrees");
  refused("TEME of the window's start", "GCRF", "source.frame");
}

// debris_motion = sgp4: the debris are where SGP4 puts them at every time the environment asks, the
// protected object is integrated from its SGP4 state at the start. The episode's closest approach is
// checked against an independent minimisation: the protected object's integrated path (a fresh
// propagation to each trial time) against SGP4's debris, by golden-section search.
TEST(TleImportTest, Sgp4DebrisMoveBySgp4InTheEnvironment) {
  TleImportOptions options;
  options.debris_motion = "sgp4";
  const std::vector<Scenario> bank = imported(options);
  ASSERT_FALSE(bank.empty());
  const Scenario& scenario = bank.front();
  EXPECT_EQ(scenario.debris_motion, "sgp4");
  const Screened& s = screened();
  const Sgp4 parent(s.parent);
  EXPECT_LT(
      (scenario.objects[0].state.position_m - parent.state_at_mjd2000(scenario.epoch_mjd2000).position_m)
          .norm(),
      1e-6);
  std::vector<Sgp4> debris;
  for (std::size_t j = 1; j < scenario.objects.size(); ++j) {
    const auto& [line1, line2] = scenario.source.element_sets[j];
    debris.emplace_back(parse_tle(line1, line2));
    EXPECT_LT((scenario.objects[j].state.position_m -
               debris.back().state_at_mjd2000(scenario.epoch_mjd2000).position_m)
                  .norm(),
              1e-6);
  }
  // The bank says so, and a default bank does not carry the key at all.
  EXPECT_NE(bank_text({scenario}).find("\"debris_motion\":\"sgp4\""), std::string::npos);
  EXPECT_EQ(bank_text(imported()).find("debris_motion"), std::string::npos);
  EXPECT_EQ(parse_bank(bank_text({scenario}), "b.jsonl")[0].debris_motion, "sgp4");

  EnvironmentOptions env_options;
  env_options.first_decision_lead_s = std::nullopt;
  Environment env(env_options);
  env.reset(scenario, 1);
  while (!env.done()) (void)env.step(Action{Vec3::Zero(), -1.0});
  const double env_miss_m = env.outcome().min_miss_m;

  const ForceModel model = ForceModel::parse(scenario.force_model, constants_by_name(scenario.constants));
  const auto nearest_debris_m = [&](double t_s, const Vec3& own) {
    double best = std::numeric_limits<double>::infinity();
    for (const Sgp4& d : debris)
      best = std::min(best,
                      (d.state_at_mjd2000(scenario.epoch_mjd2000 + t_s / 86400.0).position_m - own).norm());
    return best;
  };
  // A scan every 2 s within 10 minutes of each nominal TCA, along one integration of the protected object.
  std::vector<double> grid;
  for (std::size_t j = 1; j < scenario.objects.size(); ++j) {
    for (double t = *scenario.objects[j].nominal_tca_s - 600.0;
         t <= *scenario.objects[j].nominal_tca_s + 600.0; t += 2.0) {
      if (t > 0.0 && t < scenario.duration_s) grid.push_back(t);
    }
  }
  std::sort(grid.begin(), grid.end());
  grid.erase(std::unique(grid.begin(), grid.end()), grid.end());
  double best_t = 0.0, best_d = std::numeric_limits<double>::infinity();
  Propagator own(model, 0.0, {scenario.objects[0].state});
  own.sample(grid, [&](double t, const std::vector<CartesianState>& states) {
    const double d = nearest_debris_m(t, states[0].position_m);
    if (d < best_d) best_d = d, best_t = t;
  });
  // Golden section on the best bracket, each trial a fresh integration from 10 s before it.
  Propagator to_bracket(model, 0.0, {scenario.objects[0].state});
  to_bracket.propagate_to(best_t - 10.0);
  const CartesianState before = to_bracket.state(0);
  const auto distance = [&](double t_s) {
    Propagator p(model, best_t - 10.0, {before});
    p.propagate_to(t_s);
    return nearest_debris_m(t_s, p.state(0).position_m);
  };
  double a = best_t - 2.0, b = best_t + 2.0;
  const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int i = 0; i < 40; ++i) {
    const double x1 = b - phi * (b - a), x2 = a + phi * (b - a);
    if (distance(x1) < distance(x2)) {
      b = x2;
    } else {
      a = x1;
    }
  }
  const double scan_miss_m = distance(0.5 * (a + b));
  std::cout << "[ sgp4 env ] " << scenario.id << ": the episode's closest approach " << env_miss_m
            << " m, the independent minimisation " << scan_miss_m
            << " m (screened with SGP4 for both: " << s.result.conjunctions.front().miss_m << " m)\n";
  EXPECT_NEAR(env_miss_m, scan_miss_m, 0.05);
}

// Why debris_motion = sgp4 does not keep the screened misses: the protected object, integrated under
// j2 from its SGP4 state, leaves its own SGP4 path by about a kilometre a day (docs/catalog.md quotes
// these numbers).
TEST(TleImportTest, AnIntegratedSgp4StateDriftsFromItsSgp4Path) {
  const std::vector<TwoLineElementSet> active =
      read_tle_file(fs::path(CAMBENCH_DATA_DIR) / "tle" / "active-2023-185.txt");
  const ForceModel model = ForceModel::parse("j2", constants_by_name("wgs72"));
  for (const std::int64_t number : {33591, 38771}) {  // NOAA 19, METOP-B
    const TwoLineElementSet* tle = nullptr;
    for (const TwoLineElementSet& t : active) tle = t.catalog_number == number ? &t : tle;
    ASSERT_NE(tle, nullptr);
    const Sgp4 sgp4(*tle);
    const double start_mjd2000 = 7945.0;  // 2021-10-02, the debris clouds' epoch
    Propagator integrated(model, 0.0, {sgp4.state_at_mjd2000(start_mjd2000)});
    integrated.propagate_to(86400.0);
    const double drift_m =
        (integrated.state(0).position_m - sgp4.state_at_mjd2000(start_mjd2000 + 1.0).position_m).norm();
    std::cout << "[ drift    ] " << tle->name << ": " << drift_m << " m after a day\n";
    EXPECT_GT(drift_m, 100.0);
    EXPECT_LT(drift_m, 5000.0);
  }
}

TEST(TleImportTest, OptionsOutsideTheirRangesAreRefused) {
  TleImportOptions options;
  options.lead_days = 0.0;
  EXPECT_THROW(imported(options), std::invalid_argument);
  options = {};
  options.hbr_m = -1.0;
  EXPECT_THROW(imported(options), std::invalid_argument);
  options = {};
  options.force_model = "j9";
  EXPECT_THROW(imported(options), std::invalid_argument);
  options = {};
  options.debris_motion = "kepler";
  EXPECT_THROW(imported(options), std::invalid_argument);
}

// Both importers' options say what is out of range, naming the field, before anything is imported.
TEST(ImportOptionsTest, IsValidNamesTheField) {
  const auto why = [](const auto& options) {
    std::string error;
    return options.IsValid(&error) ? std::string("valid") : error;
  };
  EXPECT_EQ(why(CdmImportOptions{}), "valid");
  EXPECT_EQ(why(TleImportOptions{}), "valid");
  CdmImportOptions cdm;
  // A 30-day lead would make a 60-day window, which generate and screen refuse.
  for (const double lead : {15.001, 30.0, std::numeric_limits<double>::quiet_NaN()}) {
    cdm.lead_days = lead;
    EXPECT_EQ(why(cdm), "lead_days: must be in (0, 15] days (the window, twice the lead, is at most 30 days)")
        << lead;
  }
  cdm.lead_days = 15.0;
  EXPECT_EQ(why(cdm), "valid");
  cdm = {};
  cdm.hbr_m = 0.0;
  EXPECT_EQ(why(cdm), "hbr_m: must be in (0, 1e4) m");
  cdm = {};
  cdm.fuel_mps = -1.0;
  EXPECT_EQ(why(cdm), "fuel_mps: must be in [0, 1e4] m/s");
  cdm = {};
  cdm.force_model = "j9x";
  EXPECT_EQ(why(cdm).rfind("force_model: ", 0), 0u) << why(cdm);
  TleImportOptions tle;
  tle.debris_motion = "kepler";
  EXPECT_EQ(why(tle), "debris_motion: 'kepler' is not force-model or sgp4");
  tle = {};
  tle.hbr_m = 1e4;
  EXPECT_EQ(why(tle), "hbr_m: must be in (0, 1e4) m");
}

}  // namespace
}  // namespace cambench
