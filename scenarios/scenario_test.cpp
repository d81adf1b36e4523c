#include "cambench/scenarios/scenario.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "cambench/astro/constants.h"
#include "cambench/astro/kepler.h"
#include "cambench/astro/propagator.h"
#include "cambench/scenarios/importers.h"
#include "cambench/scenarios/space_navigator.h"

namespace cambench {
namespace {

namespace fs = std::filesystem;

fs::path sn_dir() { return fs::path(CAMBENCH_DATA_DIR) / "space-navigator"; }

std::vector<Scenario> space_navigator_bank() {
  std::vector<Scenario> bank;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(sn_dir())) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  bank.reserve(files.size());
  for (const fs::path& p : files)
    bank.push_back(scenario_from_space_navigator(read_space_navigator_file(p.string())));
  return bank;
}

Scenario generated_example() {
  Scenario s;
  s.id = "gen-7-000003";
  s.epoch_mjd2000 = 8766.25;
  s.duration_s = 86400.0;
  s.mu_m3ps2 = 3.986004418e14;
  s.objects.push_back({"PROTECTED",
                       elements_to_state({7.1e6, 0.001, 0.9, 0.1, 0.2, 0.3}, s.mu_m3ps2),
                       12.5,
                       10.0,
                       {},
                       0.0,
                       {}});
  Mat6 cov = Mat6::Identity() * 100.0;
  cov(1, 0) = cov(0, 1) = 12.25;
  s.objects.push_back({"DEBRIS0", elements_to_state({7.2e6, 0.002, 2.0, 1.1, 0.2, 3.3}, s.mu_m3ps2), 0.3, 0.0,
                       cov, 86400.0, 4321.5});
  s.hbr_m = 12.8;
  s.source.kind = "generated";
  s.source.generator = "cambench.retrograde/1";
  s.source.seed = 18446744073709551615ULL;
  s.source.index = 3;
  s.source.parameters = {{"n_debris", 1}, {"window_days", 1}, {"pos_sigma_m", 0}};
  return s;
}

TEST(ScenarioTest, LinesRoundTripByteForByte) {
  std::vector<Scenario> bank = space_navigator_bank();
  bank.push_back(generated_example());
  for (const Scenario& s : bank) {
    const std::string line = scenario_to_json_line(s);
    EXPECT_EQ(line.find('\n'), std::string::npos);
    EXPECT_EQ(line.rfind("{\"schema\":\"cambench.scenario/1\"", 0), 0u) << line.substr(0, 60);
    const Scenario back = scenario_from_json_line(line, "bank.jsonl", 1);
    EXPECT_EQ(scenario_to_json_line(back), line) << s.id;
    EXPECT_EQ(back.objects.size(), s.objects.size());
    EXPECT_EQ(back.objects[0].state.position_m, s.objects[0].state.position_m);
  }
  const Scenario g = scenario_from_json_line(scenario_to_json_line(generated_example()), "b", 1);
  EXPECT_EQ(g.source.seed, 18446744073709551615ULL);
  EXPECT_EQ(g.source.parameters[1].first, "window_days");
  ASSERT_TRUE(g.objects[1].covariance_rtn.has_value());
  EXPECT_EQ((*g.objects[1].covariance_rtn)(0, 1), 12.25);
  EXPECT_EQ(g.hbr_m, 12.8);
}

TEST(ScenarioTest, BankFilesAreWrittenWholeAndReadBack) {
  const fs::path dir = fs::path(::testing::TempDir()) / "cambench_bank_test";
  fs::create_directories(dir);
  const std::string path = (dir / "bank.jsonl").string();
  const std::vector<Scenario> bank = space_navigator_bank();
  write_bank(path, bank);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  const std::vector<Scenario> back = read_bank(path);
  ASSERT_EQ(back.size(), bank.size());
  write_bank((dir / "again.jsonl").string(), back);
  std::ifstream a(path), b(dir / "again.jsonl");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(a), {}),
            std::string(std::istreambuf_iterator<char>(b), {}));
  EXPECT_THROW(read_bank((dir / "missing.jsonl").string()), BankError);
  // A device is written in place, never replaced by a rename.
  write_bank("/dev/null", bank);
  EXPECT_FALSE(fs::is_regular_file("/dev/null"));
  EXPECT_THROW(write_bank((dir / "no-such-dir" / "b.jsonl").string(), bank), BankError);
}

// Each bad field is reported with the bank's file, the line and the field's path.
TEST(ScenarioTest, BadLinesNameLineAndField) {
  const std::string good = scenario_to_json_line(generated_example());
  const auto message = [](const std::string& line) {
    try {
      scenario_from_json_line(line, "bank.jsonl", 7);
    } catch (const BankError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const auto replaced = [&good](const std::string& from, const std::string& to) {
    std::string s = good;
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  };
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"{not json", "bank.jsonl:7: line: not valid JSON"},
      // A number past double's range is nlohmann's out_of_range, not a parse_error (found by fuzzing).
      {replaced("\"radius_m\":0.3", "\"radius_m\":2e261728707226673"),
       "bank.jsonl:7: line: not valid JSON ([json.exception.out_of_range.406] number overflow"},
      {replaced("cambench.scenario/1", "cambench.scenario/9"),
       "bank.jsonl:7: schema: 'cambench.scenario/9' is not"},
      {replaced("\"radius_m\":0.3", "\"radius_m\":-0.3"),
       "bank.jsonl:7: objects[1].radius_m: must be positive"},
      {replaced("\"radius_m\":12.5", "\"radius_m\":null"),
       "bank.jsonl:7: objects[0].radius_m: expected a number"},
      {replaced("\"end_s\":86400.0", "\"end_s\":0.0"), "bank.jsonl:7: window.end_s: must be after"},
      {replaced("\"force_model\":\"j2\"", "\"force_model\":\"j9\""),
       "bank.jsonl:7: force_model: unknown force model term 'j9'"},
      {replaced("\"constants\":\"egm96\"", "\"constants\":\"moon\""),
       "bank.jsonl:7: constants: unknown constants set"},
      {replaced("\"role\":\"debris\"", "\"role\":\"protected\""),
       "bank.jsonl:7: objects[1].role: expected 'debris'"},
      {replaced("\"a_m\":7100000.0", "\"a_m\":7100100.0"),
       "bank.jsonl:7: objects[0].elements: disagree with the state"},
      {replaced("\"kind\":\"generated\"", "\"kind\":\"sgp4\""),
       "bank.jsonl:7: source.kind: 'sgp4' is not generated, cdm, space-navigator or tle"},
      {replaced("\"id\":\"gen-7-000003\",", ""), "bank.jsonl:7: id: missing"},
      // Ids that would cut or split a CSV row.
      {replaced("\"id\":\"gen-7-000003\"", "\"id\":\"gen\\u0000x\""),
       "bank.jsonl:7: id: holds a control character (byte 0)"},
      {replaced("\"id\":\"gen-7-000003\"", "\"id\":\"gen\\nx\""),
       "bank.jsonl:7: id: holds a control character (byte 10)"},
      {replaced("\"id\":\"gen-7-000003\"", "\"id\":\"" + std::string(300, 'x') + "\""),
       "bank.jsonl:7: id: longer than 256 bytes"},
      // A key given twice would lose one of its values silently, at any depth.
      {replaced("\"id\":\"gen-7-000003\"", "\"id\":\"gen-7-000003\",\"id\":\"other\""),
       "bank.jsonl:7: id: given twice in one object"},
      {replaced("\"a_m\":7100000.0", "\"a_m\":7100000.0,\"a_m\":7100000.0"),
       "bank.jsonl:7: a_m: given twice in one object"},
  };
  for (const auto& [line, expected] : cases) {
    EXPECT_NE(message(line).find(expected), std::string::npos) << message(line);
  }
  EXPECT_EQ(message(replaced("\"id\":\"gen-7-000003\"", "\"id\":\"d\u00e9bris, 7\"")), "no error");
  // A state below the surface, and one that does not close: named by the state's path.
  Scenario low = generated_example();
  low.objects[1].state = elements_to_state({6.5e6, 0.05, 0.3, 0, 0, 0}, low.mu_m3ps2);
  EXPECT_NE(message(scenario_to_json_line(low)).find("objects[1].state: perigee radius"), std::string::npos)
      << message(scenario_to_json_line(low));
  low.surface_impacts = false;  // a point-mass Earth: allowed, as Space Navigator's debris need
  EXPECT_EQ(message(scenario_to_json_line(low)), "no error");
  EXPECT_NE(message(replaced("\"surface_impacts\":true", "\"surface_impacts\":1"))
                .find("surface_impacts: expected true"),
            std::string::npos);
  std::string escaping = good;
  const auto v = escaping.find("\"v_mps\":[") + 9;
  escaping.replace(v, escaping.find(',', v) - v, "20000.0");
  EXPECT_NE(message(escaping).find("objects[0].state: specific energy"), std::string::npos)
      << message(escaping);
}

// The importer carries each object from its own epoch to the window's start: taken back to that
// epoch, the state is the file's elements' state.
TEST(ScenarioTest, SpaceNavigatorImportKeepsEveryObjectsElements) {
  for (const auto& entry : fs::directory_iterator(sn_dir())) {
    const SpaceNavigatorFile f = read_space_navigator_file(entry.path().string());
    const Scenario s = scenario_from_space_navigator(f);
    EXPECT_EQ(s.id, entry.path().stem().string());
    EXPECT_EQ(s.epoch_mjd2000, f.start_mjd2000);
    EXPECT_DOUBLE_EQ(s.duration_s, (f.end_mjd2000 - f.start_mjd2000) * 86400.0);
    EXPECT_EQ(s.force_model, "two-body");
    EXPECT_FALSE(s.surface_impacts);
    ASSERT_EQ(s.objects.size(), f.objects.size());
    for (std::size_t k = 0; k < f.objects.size(); ++k) {
      const SpaceNavigatorObject& o = f.objects[k];
      const CartesianState at_own_epoch =
          kepler_propagate(s.objects[k].state, s.mu_m3ps2, (o.epoch_mjd2000 - f.start_mjd2000) * 86400.0);
      const CartesianState expected = elements_to_state(o.elements, o.mu_central_m3ps2);
      EXPECT_LT((at_own_epoch.position_m - expected.position_m).norm(), 1e-5)
          << entry.path() << " " << o.name;
      EXPECT_EQ(s.objects[k].radius_m, o.radius_m);
      EXPECT_EQ(s.objects[k].fuel_mps, o.fuel_mps);
      // Each debris is given at its collision time.
      if (k > 0) {
        EXPECT_EQ(*s.objects[k].nominal_tca_s, (o.epoch_mjd2000 - f.start_mjd2000) * 86400.0);
      }
    }
  }
}

// Space Navigator's collision_8 has a distance minimum 1.3 s after the start; with all four objects
// in one state CVODE 6.4.1 used to stop there ("root found at and very near t").
TEST(ScenarioTest, SpaceNavigatorEarlyMinimumDoesNotStopThePropagation) {
  const Scenario s =
      scenario_from_space_navigator(read_space_navigator_file((sn_dir() / "collision_8.env").string()));
  std::vector<CartesianState> states;
  for (const ScenarioObject& o : s.objects) states.push_back(o.state);
  PropagatorOptions options;
  options.detect_surface_impact = false;
  Constants constants = constants_by_name(s.constants);
  constants.mu_m3ps2 = s.mu_m3ps2;
  Propagator p(ForceModel::parse(s.force_model, constants), 0.0, states, options);
  p.watch_closest_approaches(0);
  const std::vector<ClosestApproach> approaches = p.propagate_to(s.duration_s);
  ASSERT_FALSE(approaches.empty());
  EXPECT_NEAR(approaches.front().tca_s, 1.3376, 1e-4);
  EXPECT_EQ(p.time_s(), s.duration_s);
}

// A CARA conjunction as a scenario: carried forward again from the epoch, the two objects meet at the
// TCA (one lead after the epoch) with the CDM's miss distance, and keep the CDM's covariances.
TEST(ScenarioTest, CdmImportPutsTheConjunctionOneLeadAfterTheEpoch) {
  const Cdm cdm = read_cdm_file((fs::path(CAMBENCH_DATA_DIR) / "cdm" / "cara" /
                                 "000020580_conj_000022015_20210315_212955_20210313_065123.cdm")
                                    .string());
  const Scenario s = scenario_from_cdm(cdm);
  EXPECT_EQ(s.source.kind, "cdm");
  EXPECT_EQ(s.hbr_m, 10.0);
  EXPECT_NEAR(s.epoch_mjd2000, cdm.tca_mjd2000 - 1.0, 1e-12);
  EXPECT_EQ(s.duration_s, 2 * 86400.0);
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_EQ(s.objects[0].fuel_mps, 10.0);
  EXPECT_EQ(*s.objects[1].covariance_rtn, cdm.objects[1].covariance_rtn);
  EXPECT_EQ(s.objects[1].covariance_epoch_s, 86400.0);
  EXPECT_EQ(s.objects[1].nominal_tca_s, 86400.0);
  EXPECT_FALSE(s.objects[0].nominal_tca_s);
  std::vector<CartesianState> states = {s.objects[0].state, s.objects[1].state};
  Propagator forward(ForceModel::parse(s.force_model), 0.0, states);
  forward.propagate_to(86400.0);
  EXPECT_LT((forward.state(0).position_m - cdm.objects[0].state.position_m).norm(), 1.0);
  EXPECT_LT((forward.state(1).position_m - cdm.objects[1].state.position_m).norm(), 1.0);
  const std::vector<ClosestApproach> found =
      find_conjunctions(ForceModel::parse(s.force_model), 0.0, states, s.duration_s);
  const auto tca = std::find_if(found.begin(), found.end(),
                                [](const ClosestApproach& c) { return std::abs(c.tca_s - 86400.0) < 1.0; });
  ASSERT_NE(tca, found.end());
  EXPECT_NEAR(tca->miss_m, *cdm.miss_distance_m, 1.0);  // the CDM quotes the miss in whole metres
  // And it is a valid bank line.
  EXPECT_EQ(scenario_to_json_line(scenario_from_json_line(scenario_to_json_line(s), "b", 1)),
            scenario_to_json_line(s));
  // Without any HBR the import asks for one.
  const Cdm no_hbr =
      read_cdm_file((fs::path(CAMBENCH_DATA_DIR) / "cdm" / "ccsds-examples" / "CDMExample1.txt").string());
  EXPECT_THROW(scenario_from_cdm(no_hbr), CdmError);
  CdmImportOptions with_hbr;
  with_hbr.hbr_m = 5.0;
  EXPECT_EQ(scenario_from_cdm(no_hbr, with_hbr).objects[0].radius_m, 2.5);
}

// Physics check of the import: in Space Navigator's generated files each debris's epoch is its
// collision time, so screening the imported scenario finds each debris there, passing close by.
TEST(ScenarioTest, ImportedSpaceNavigatorDebrisMeetTheProtectedObjectAtTheirEpochs) {
  for (int n : {0, 5, 13}) {
    const fs::path file = sn_dir() / ("collision_" + std::to_string(n) + ".env");
    const SpaceNavigatorFile f = read_space_navigator_file(file.string());
    const Scenario s = scenario_from_space_navigator(f);
    Constants c = constants_by_name(s.constants);
    c.mu_m3ps2 = s.mu_m3ps2;
    std::vector<CartesianState> states;
    for (const ScenarioObject& o : s.objects) states.push_back(o.state);
    PropagatorOptions options;
    options.detect_surface_impact = s.surface_impacts;
    const std::vector<ClosestApproach> found =
        find_conjunctions(ForceModel::parse(s.force_model, c), 0.0, states, s.duration_s, 0, {}, options);
    for (std::size_t k = 1; k < f.objects.size(); ++k) {
      const double tc = (f.objects[k].epoch_mjd2000 - f.start_mjd2000) * 86400.0;
      const auto hit = std::find_if(found.begin(), found.end(), [&](const ClosestApproach& ca) {
        return ca.object == static_cast<int>(k) && std::abs(ca.tca_s - tc) < 60.0;
      });
      ASSERT_NE(hit, found.end()) << file << " " << f.objects[k].name;
      EXPECT_LT(hit->miss_m, 2000.0) << file << " " << f.objects[k].name;
    }
  }
}

}  // namespace
}  // namespace cambench
