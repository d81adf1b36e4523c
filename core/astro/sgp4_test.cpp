// SGP4 against Vallado's verification set: every state of tcppver.out (Vallado, Crawford, Hujsak &
// Kelso 2006, operation mode 'i', WGS72) from the element sets of SGP4-VER.TLE, and the published
// algorithm's error codes where that output stops.
#include "cambench/astro/sgp4.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace cambench {
namespace {

namespace fs = std::filesystem;

fs::path sgp4_data() { return fs::path(CAMBENCH_DATA_DIR) / "sgp4"; }

struct VerificationCase {
  TwoLineElementSet tle;
  double start_min = 0, stop_min = 0, step_min = 0;
};

// The element sets in order, with the start, stop and step the file writes after column 69.
std::vector<VerificationCase> verification_cases() {
  std::ifstream in(sgp4_data() / "SGP4-VER.TLE");
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("1 ", 0) == 0 || line.rfind("2 ", 0) == 0) lines.push_back(line);
  }
  std::vector<VerificationCase> cases;
  TleParseOptions options;
  options.verify_checksum = false;  // the last three sets are hand-edited copies of real ones
  options.allow_trailing_text = true;
  for (std::size_t i = 0; i + 1 < lines.size(); i += 2) {
    VerificationCase c;
    c.tle = parse_tle(lines[i], lines[i + 1], {"SGP4-VER.TLE", static_cast<long>(i)}, options);
    std::istringstream times(lines[i + 1].substr(69));
    times >> c.start_min >> c.stop_min >> c.step_min;
    cases.push_back(c);
  }
  return cases;
}

struct ReferenceState {
  double minutes;
  double r_km[3], v_kmps[3];
};
struct ReferenceSection {
  long catalog_number;
  std::vector<ReferenceState> states;
};

std::vector<ReferenceSection> reference_sections() {
  std::ifstream in(sgp4_data() / "tcppver.out");
  std::vector<ReferenceSection> sections;
  for (std::string line; std::getline(in, line);) {
    std::istringstream fields(line);
    if (line.find("xx") != std::string::npos) {
      ReferenceSection section;
      fields >> section.catalog_number;
      sections.push_back(section);
      continue;
    }
    ReferenceState state{};
    fields >> state.minutes >> state.r_km[0] >> state.r_km[1] >> state.r_km[2] >> state.v_kmps[0] >>
        state.v_kmps[1] >> state.v_kmps[2];
    if (fields) sections.back().states.push_back(state);
  }
  return sections;
}

// Where tcppver.out stops before a case's stop time, the next time must fail with the algorithm's
// code. These are the codes of Vallado's code for these times (python3-sgp4 2.15, its port, gives
// the same: scripts/sgp4_oracle.py); the reference output only shows that the run stopped.
const std::map<long, int> kExpectedStops = {
    {22312, 1},              // drag drives the mean eccentricity out of range
    {28350, 1}, {28872, 6},  // decays
    {29141, 6}, {33333, 4},  // eccentricity 0.995: the semi-latus rectum turns negative
    {33334, 3},              // mean motion 1e-5 rev/day: fails at its epoch
    {20413, 6},              // the second case, 1,844,000 minutes on
};

TEST(Sgp4Test, ReproducesEveryStateOfTheVerificationSet) {
  const std::vector<VerificationCase> cases = verification_cases();
  const std::vector<ReferenceSection> sections = reference_sections();
  ASSERT_EQ(cases.size(), 33u);
  ASSERT_EQ(sections.size(), cases.size());
  int compared = 0, stops = 0, deep = 0;
  double worst_position_m = 0.0, worst_velocity_mps = 0.0;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const VerificationCase& c = cases[k];
    const ReferenceSection& section = sections[k];
    SCOPED_TRACE("object " + std::to_string(section.catalog_number));
    ASSERT_EQ(section.catalog_number, c.tle.catalog_number);
    const Sgp4 sgp4(c.tle, Sgp4Mode::kImproved);
    deep += sgp4.deep_space() ? 1 : 0;
    const bool fails_at_epoch = section.catalog_number == 33334;
    if (!fails_at_epoch) {
      for (const ReferenceState& ref : section.states) {
        const Sgp4State state = sgp4.evaluate_minutes(ref.minutes);
        ASSERT_TRUE(state.ok()) << "t = " << ref.minutes << " min: " << sgp4_error_meaning(state.error_code);
        for (int i = 0; i < 3; ++i) {
          const double dr_m = std::fabs(state.teme.position_m[i] - 1000.0 * ref.r_km[i]);
          const double dv_mps = std::fabs(state.teme.velocity_mps[i] - 1000.0 * ref.v_kmps[i]);
          EXPECT_LT(dr_m, 1e-3) << "t = " << ref.minutes << " min, axis " << i;
          EXPECT_LT(dv_mps, 1e-3) << "t = " << ref.minutes << " min, axis " << i;
          worst_position_m = std::max(worst_position_m, dr_m);
          worst_velocity_mps = std::max(worst_velocity_mps, dv_mps);
        }
        ++compared;
      }
    }
    // Does the output stop before the case's stop time? Then the next time must fail.
    const double last_min = section.states.back().minutes;
    const bool stopped = fails_at_epoch || std::fabs(last_min - c.stop_min) > 1e-6;
    const auto expected = kExpectedStops.find(section.catalog_number);
    const bool second_20413 = section.catalog_number == 20413 && c.start_min > 1e6;
    if (section.catalog_number == 20413 && !second_20413) {
      EXPECT_FALSE(stopped);
      continue;
    }
    EXPECT_EQ(stopped, expected != kExpectedStops.end());
    if (!stopped) continue;
    ++stops;
    const double next_min = fails_at_epoch ? 0.0 : last_min + c.step_min;
    const Sgp4State failed = sgp4.evaluate_minutes(next_min);
    EXPECT_EQ(failed.error_code, expected->second) << "t = " << next_min << " min";
    try {
      (void)sgp4.state_at_minutes(next_min);
      ADD_FAILURE() << "state_at_minutes did not throw";
    } catch (const Sgp4Error& e) {
      EXPECT_EQ(static_cast<int>(e.code()), expected->second);
      EXPECT_EQ(e.catalog_number(), c.tle.catalog_number);
      EXPECT_NE(std::string(e.what()).find("object " + std::to_string(c.tle.catalog_number)),
                std::string::npos);
      EXPECT_NE(std::string(e.what()).find("code " + std::to_string(expected->second)), std::string::npos);
    }
  }
  EXPECT_EQ(stops, 7);
  EXPECT_GE(compared, 600);
  EXPECT_GE(deep, 15);
  std::cout << "[ sgp4     ] " << compared << " states, worst position error " << worst_position_m
            << " m, velocity " << worst_velocity_mps << " m/s; " << stops << " stops with their codes\n";
}

// The one line the reference prints for 33334 is not a state of it: Vallado's driver writes its last
// vectors when the initialisation fails, and those are 33333's final ones.
TEST(Sgp4Test, TheReferenceLineOf33334IsTheStaleStateOf33333) {
  const std::vector<ReferenceSection> sections = reference_sections();
  const ReferenceSection* s33333 = nullptr;
  const ReferenceSection* s33334 = nullptr;
  for (const ReferenceSection& s : sections) {
    if (s.catalog_number == 33333) s33333 = &s;
    if (s.catalog_number == 33334) s33334 = &s;
  }
  ASSERT_TRUE(s33333 && s33334);
  ASSERT_EQ(s33334->states.size(), 1u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(s33334->states[0].r_km[i], s33333->states.back().r_km[i]);
}

TEST(Sgp4Test, OperationModesDifferOnlyWhereAfspcCodeDid) {
  // 'a' changes the sidereal time (a 1970 fit) and the node's range in the Lyddane branch: for a
  // near-earth orbit the states stay within millimetres over a day, for a low-inclination deep-space
  // one they may differ more but stay close.
  for (const VerificationCase& c : verification_cases()) {
    if (c.tle.catalog_number != 5 && c.tle.catalog_number != 9998) continue;
    const Sgp4 improved(c.tle, Sgp4Mode::kImproved);
    const Sgp4 afspc(c.tle, Sgp4Mode::kAfspc);
    for (double t = 0.0; t <= 1440.0; t += 60.0) {
      const Vec3 d = improved.state_at_minutes(t).position_m - afspc.state_at_minutes(t).position_m;
      if (c.tle.catalog_number == 5) {
        EXPECT_LT(d.norm(), 1e-3) << t;
      } else {
        EXPECT_LT(d.norm(), 100.0) << t;
      }
    }
  }
}

TEST(Sgp4Test, TimesBeyondTwoCenturiesOrNotFiniteAreRefused) {
  const Sgp4 sgp4(verification_cases().front().tle);
  for (const double t : {1.1e8, -1.1e8, std::nan(""), std::numeric_limits<double>::infinity()}) {
    EXPECT_EQ(sgp4.evaluate_minutes(t).error_code, 7) << t;
  }
  EXPECT_THROW((void)sgp4.state_at_minutes(2e8), Sgp4Error);
  EXPECT_TRUE(sgp4.evaluate_minutes(1e5).ok());
}

TEST(Sgp4Test, StatesAtAbsoluteTimesMatchMinutesFromEpoch) {
  const VerificationCase c = verification_cases().front();
  const Sgp4 sgp4(c.tle);
  const CartesianState a = sgp4.state_at_minutes(360.0);
  const CartesianState b = sgp4.state_at_mjd2000(c.tle.epoch_mjd2000 + 0.25);
  EXPECT_LT((a.position_m - b.position_m).norm(), 1e-3);
  // Object 5's epoch is 2000-06-27T18:50:19.733568 UTC (tcppver.out's time column for t = 360 min
  // says 2000-06-28 00:50:19.733571).
  EXPECT_NEAR(c.tle.epoch_mjd2000, 178.78495062, 1e-9);
}

TEST(Sgp4Test, EvaluationsAreIndependentOfOrderForResonantOrbits) {
  // The resonance integration restarts from epoch: a time reached after a later one gives the same
  // bits as reached first.
  for (const VerificationCase& c : verification_cases()) {
    if (c.tle.catalog_number != 8195 && c.tle.catalog_number != 28626) continue;
    const Sgp4 sgp4(c.tle);
    const CartesianState first = sgp4.state_at_minutes(1000.0);
    (void)sgp4.state_at_minutes(2880.0);
    (void)sgp4.state_at_minutes(-500.0);
    const CartesianState again = sgp4.state_at_minutes(1000.0);
    EXPECT_EQ(first.position_m, again.position_m);
    EXPECT_EQ(first.velocity_mps, again.velocity_mps);
  }
}

}  // namespace
}  // namespace cambench
