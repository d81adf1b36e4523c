#include "cambench/scenarios/space_navigator.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

namespace cambench {
namespace {

namespace fs = std::filesystem;

fs::path data_dir() { return fs::path(CAMBENCH_DATA_DIR) / "space-navigator"; }

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string error_of(const std::string& text) {
  try {
    parse_space_navigator(text, "bad.env");
  } catch (const SpaceNavigatorError& e) {
    return e.what();
  }
  return "no error";
}

TEST(SpaceNavigatorTest, HandMadeScenario) {
  const SpaceNavigatorFile f = read_space_navigator_file((data_dir() / "collision.env").string());
  EXPECT_EQ(f.start_mjd2000, 6599.95);
  EXPECT_EQ(f.end_mjd2000, 6600.05);
  ASSERT_EQ(f.objects.size(), 2u);
  const SpaceNavigatorObject& p = f.objects[0];
  EXPECT_EQ(p.name, "PROTECTED");
  EXPECT_EQ(p.epoch_mjd2000, 6600.0);
  EXPECT_EQ(p.elements.a_m, 7800000.0);
  EXPECT_EQ(p.elements.e, 0.001);
  EXPECT_EQ(p.elements.i_rad, 0.017453292519943295);
  EXPECT_EQ(p.mu_central_m3ps2, 398600800000000.0);
  EXPECT_EQ(p.radius_m, 100.0);
  EXPECT_EQ(p.fuel_mps, 10.0);
  EXPECT_EQ(f.objects[1].name, "DEBRIS");
  EXPECT_EQ(f.objects[1].elements.i_rad, 1.5707963267948966);
  EXPECT_EQ(f.objects[1].radius_m, 0.1);
}

// Every file: the elements are the file's numbers, exactly (read here independently with strtod).
TEST(SpaceNavigatorTest, AllPublishedFilesReproduceTheirElements) {
  int files = 0;
  for (const fs::directory_entry& entry : fs::directory_iterator(data_dir())) {
    SCOPED_TRACE(entry.path().string());
    const SpaceNavigatorFile f = read_space_navigator_file(entry.path().string());
    std::istringstream lines(slurp(entry.path()));
    std::vector<std::string> text;
    for (std::string l; std::getline(lines, l);) text.push_back(l);
    ASSERT_EQ(text.size(), 2 + 5 * f.objects.size());
    for (std::size_t k = 0; k < f.objects.size(); ++k) {
      const std::string& elements_line = text[2 + 5 * k + 2];
      std::vector<double> expected;
      const char* p = elements_line.c_str();
      for (char* end = nullptr;; p = end + 1) {
        expected.push_back(std::strtod(p, &end));
        if (*end != ',') break;
      }
      ASSERT_EQ(expected.size(), 6u);
      const KeplerianElements& el = f.objects[k].elements;
      EXPECT_EQ(el.a_m, expected[0]);
      EXPECT_EQ(el.e, expected[1]);
      EXPECT_EQ(el.i_rad, expected[2]);
      EXPECT_EQ(el.raan_rad, expected[3]);
      EXPECT_EQ(el.argp_rad, expected[4]);
      EXPECT_EQ(el.mean_anomaly_rad, expected[5]);
    }
    EXPECT_EQ(f.objects.front().name, "PROTECTED");
    ++files;
  }
  EXPECT_EQ(files, 21);
}

// Inclinations above pi (collision_0's protected object) mean the usual rotation of the orbit, the
// same state as i' = 2 pi - i, RAAN' = RAAN + pi, argp' = argp + pi.
TEST(SpaceNavigatorTest, InclinationsAbovePiAreTheRotatedOrbit) {
  const SpaceNavigatorFile f = read_space_navigator_file((data_dir() / "collision_0.env").string());
  const KeplerianElements& el = f.objects[0].elements;
  ASSERT_GT(el.i_rad, std::numbers::pi);
  const double pi = std::numbers::pi;
  const KeplerianElements equivalent{
      el.a_m, el.e, 2 * pi - el.i_rad, el.raan_rad + pi, el.argp_rad + pi, el.mean_anomaly_rad};
  const double mu = f.objects[0].mu_central_m3ps2;
  const CartesianState a = elements_to_state(el, mu), b = elements_to_state(equivalent, mu);
  EXPECT_LT((a.position_m - b.position_m).norm(), 1e-6);
  EXPECT_LT((a.velocity_mps - b.velocity_mps).norm(), 1e-9);
}

TEST(SpaceNavigatorTest, MalformedFilesNameTheLine) {
  const std::string good = slurp(data_dir() / "collision.env");
  // Truncated: the last object loses its fuel line.
  const std::string truncated = good.substr(0, good.rfind('\n'));
  EXPECT_NE(error_of(truncated).find("bad.env:11: object 'DEBRIS': incomplete"), std::string::npos)
      << error_of(truncated);
  std::string nan_field = good;
  nan_field.replace(nan_field.find("7800000, 0.001, 1.57"), 7, "nan");
  EXPECT_NE(error_of(nan_field).find("bad.env:10: a: 'nan' is not a finite number"), std::string::npos)
      << error_of(nan_field);
  std::string short_line = good;
  short_line.replace(short_line.find("398600800000000, 0.1, 100, 100"), 30, "398600800000000, 0.1, 100");
  EXPECT_NE(error_of(short_line).find("bad.env:6: mu_central, mu_self, radius, safe_radius: expected 4"),
            std::string::npos)
      << error_of(short_line);
  std::string bad_window = good;
  bad_window.replace(0, 16, "6600.05, 6599.95");
  EXPECT_NE(error_of(bad_window).find("bad.env:1: end_mjd2000"), std::string::npos) << error_of(bad_window);
  std::string bad_e = good;
  bad_e.replace(bad_e.find("7800000, 0.001, 0.0174"), 14, "7800000, 1.001");
  EXPECT_NE(error_of(bad_e).find("bad.env:5: e:"), std::string::npos) << error_of(bad_e);
  EXPECT_NE(error_of("6599.95, 6600.05\nosc\n").find("no objects"), std::string::npos);
  EXPECT_NE(error_of("6599.95, 6600.05\nkep\n").find("expected 'osc'"), std::string::npos);
}

}  // namespace
}  // namespace cambench
