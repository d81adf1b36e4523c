// validate(Scenario): the one check shared by the bank reader, the importers and Environment::reset.
#include "cambench/env/scenario.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "cambench/astro/kepler.h"
#include "cambench/env/environment.h"

namespace cambench {
namespace {

constexpr double kMu = 3.986004418e14;

Scenario valid_scenario() {
  Scenario s;
  s.id = std::string("v");  // (GCC 12 warns falsely, -Wrestrict, on assigning a literal here)
  s.duration_s = 3000.0;
  s.force_model = std::string("two-body");
  s.mu_m3ps2 = kMu;
  for (double a : {7.0e6, 7.1e6}) {
    ScenarioObject o;
    o.name = s.objects.empty() ? "PROTECTED" : "DEBRIS";
    o.state = elements_to_state({a, 0.001, 0.9, 0.2, 0.3, 0.4}, kMu);
    o.radius_m = 1.0;
    o.fuel_mps = s.objects.empty() ? 10.0 : 0.0;
    s.objects.push_back(o);
  }
  return s;
}

std::string problem_of(const Scenario& s) {
  const auto p = scenario_problem(s);
  return p ? p->field + ": " + p->what : "";
}

TEST(ScenarioValidationTest, AValidScenarioPasses) {
  EXPECT_EQ(problem_of(valid_scenario()), "");
  EXPECT_NO_THROW(validate(valid_scenario()));
}

TEST(ScenarioValidationTest, EachProblemIsNamedByItsField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto with = [](auto change) {
    Scenario s = valid_scenario();
    change(s);
    return problem_of(s);
  };
  EXPECT_EQ(with([](Scenario& s) { s.id.clear(); }), "id: empty");
  EXPECT_EQ(with([](Scenario& s) { s.id = std::string("a\0b", 3); }),
            "id: holds a control character (byte 0)");
  EXPECT_EQ(with([](Scenario& s) { s.id = "a\rb"; }), "id: holds a control character (byte 13)");
  EXPECT_EQ(with([](Scenario& s) { s.id = std::string(257, 'x'); }), "id: longer than 256 bytes");
  EXPECT_EQ(with([](Scenario& s) { s.id = std::string(256, 'x'); }), "");
  // Every text a bank line holds is valid UTF-8 (found by the fuzzer: an imported object name of
  // invalid UTF-8 made the bank writer throw).
  EXPECT_EQ(with([](Scenario& s) { s.id = "caf\xc3\xa9 \xf0\x9f\x9b\xb0"; }), "");
  EXPECT_EQ(with([](Scenario& s) { s.id = "a\xfd"; }), "id: is not valid UTF-8 (byte 253 at offset 1)");
  EXPECT_EQ(with([](Scenario& s) { s.id = "\xc0\xaf"; }), "id: is not valid UTF-8 (byte 192 at offset 0)");
  EXPECT_EQ(with([](Scenario& s) { s.id = "\xed\xa0\x80"; }),
            "id: is not valid UTF-8 (byte 237 at offset 0)");
  EXPECT_EQ(with([](Scenario& s) { s.id = "x\xe2\x82"; }), "id: is not valid UTF-8 (byte 226 at offset 1)");
  EXPECT_EQ(with([](Scenario& s) { s.objects[1].name = std::string("DE\0BRIS", 7); }),
            "objects[1].name: holds a control character (byte 0)");
  EXPECT_EQ(with([](Scenario& s) { s.source.message_id = "m\xff"; }),
            "source.message_id: is not valid UTF-8 (byte 255 at offset 1)");
  EXPECT_EQ(with([](Scenario& s) { s.duration_s = 0.0; }), "window.end_s: must be after window.start_s");
  EXPECT_EQ(with([&](Scenario& s) { s.duration_s = nan; }), "window.end_s: must be after window.start_s");
  EXPECT_NE(
      with([](Scenario& s) { s.duration_s = 1e300; }).find("window.end_s: the window is longer than a year"),
      std::string::npos);
  EXPECT_NE(with([](Scenario& s) { s.constants = "egm2008"; }).find("constants: unknown"), std::string::npos);
  EXPECT_EQ(with([](Scenario& s) { s.mu_m3ps2 = -1.0; }), "mu_m3ps2: must be positive");
  EXPECT_NE(with([](Scenario& s) { s.force_model = "j7"; }).find("force_model: "), std::string::npos);
  EXPECT_EQ(with([](Scenario& s) { s.hbr_m = 0.0; }), "hbr_m: must be positive");
  EXPECT_EQ(with([](Scenario& s) { s.objects.clear(); }),
            "objects: none (the first is the protected object)");
  // import wrote a = 1e30 m, which the bank reader then refused: refused at every entry.
  EXPECT_NE(with([](Scenario& s) {
              s.objects[1].state = elements_to_state({1e10, 0.001, 0.9, 0.2, 0.3, 0.4}, kMu);
            }).find("objects[1].state: apogee radius "),
            std::string::npos);
  EXPECT_EQ(with([&](Scenario& s) { s.objects[1].state.position_m.x() = nan; }),
            "objects[1].state: not finite");
  EXPECT_EQ(with([](Scenario& s) { s.objects[1].radius_m = 0.0; }), "objects[1].radius_m: must be positive");
  EXPECT_EQ(with([](Scenario& s) { s.objects[0].fuel_mps = -1.0; }),
            "objects[0].fuel_mps: must not be negative");
  EXPECT_EQ(with([&](Scenario& s) { s.objects[1].covariance_rtn = Mat6::Constant(nan); }),
            "objects[1].covariance_rtn: not finite");
  // The position block that Pc reads holds a covariance; the velocity part is kept as the source wrote it.
  EXPECT_EQ(with([](Scenario& s) {
              Mat6 c = Mat6::Identity();
              c(2, 2) = -1.0;
              s.objects[0].covariance_rtn = c;
            }),
            "objects[0].covariance_rtn[5]: a variance cannot be negative (-1)");
  EXPECT_NE(with([](Scenario& s) {
              Mat6 c = Mat6::Identity();
              c(1, 0) = c(0, 1) = 2.0;
              s.objects[0].covariance_rtn = c;
            }).find("objects[0].covariance_rtn[1]: gives a correlation of 2"),
            std::string::npos);
  EXPECT_EQ(with([](Scenario& s) {
              Mat6 c = Mat6::Identity();
              c(4, 1) = c(1, 4) = -1.44;
              s.objects[0].covariance_rtn = c;
            }),
            "");
  EXPECT_EQ(with([&](Scenario& s) { s.objects[1].nominal_tca_s = nan; }),
            "objects[1].nominal_tca_s: not finite");
  // An open orbit is refused; a perigee inside the Earth only where the surface counts.
  EXPECT_NE(with([](Scenario& s) { s.objects[1].state.velocity_mps *= 2.0; }).find("objects[1].state: "),
            std::string::npos);
  const auto low_perigee = [](Scenario& s) {
    s.objects[1].state = elements_to_state({7.0e6, 0.2, 0.9, 0.2, 0.3, 0.4}, kMu);
  };
  EXPECT_NE(with(low_perigee).find("objects[1].state: "), std::string::npos);
  EXPECT_EQ(with([&](Scenario& s) {
              low_perigee(s);
              s.surface_impacts = false;
            }),
            "");
}

TEST(ScenarioValidationTest, TheEnvironmentRefusesAnInvalidScenarioNamingIt) {
  Scenario s = valid_scenario();
  s.objects[1].radius_m = -2.0;
  Environment env(EnvironmentOptions::preset_by_name("space-navigator"));
  try {
    env.reset(s, 1);
    FAIL();
  } catch (const InvalidScenario& e) {
    EXPECT_STREQ(e.what(), "scenario 'v': objects[1].radius_m: must be positive");
  }
}

}  // namespace
}  // namespace cambench
