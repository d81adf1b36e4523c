#include "cambench/scenarios/cdm.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "cambench/base/files.h"
#include "cambench/conjunction/collision_probability.h"
#include "cambench/scenarios/importers.h"

namespace cambench {
namespace {

namespace fs = std::filesystem;

fs::path data_dir() { return fs::path(CAMBENCH_DATA_DIR) / "cdm"; }

const std::set<std::string> kMalformed = {
    "CDM-missing-TCA.txt", "CDM-wrong-key-word.txt", "CDM-missing-object2-state-vector.txt",
    "CDM-covariance-wrong-entry-format.txt", "CDMExample1InvalidTca.txt"};

std::string error_of(const fs::path& file) {
  try {
    read_cdm_file(file.string());
  } catch (const CdmError& e) {
    return e.what();
  }
  return "no error";
}

TEST(CdmTest, EveryValidExampleAndEveryCaraMessageParses) {
  int parsed = 0;
  for (const char* folder : {"ccsds-examples", "cara"}) {
    for (const fs::directory_entry& entry : fs::directory_iterator(data_dir() / folder)) {
      if (kMalformed.count(entry.path().filename().string())) continue;
      SCOPED_TRACE(entry.path().string());
      const Cdm cdm = read_cdm_file(entry.path().string());
      ASSERT_EQ(cdm.objects.size(), 2u);
      for (const CdmObject& o : cdm.objects) {
        EXPECT_GT(o.state.position_m.norm(), 6.3e6);
        EXPECT_GT(o.covariance_rtn(0, 0), 0.0);
      }
      ++parsed;
    }
  }
  EXPECT_EQ(parsed, 23 + 53);
}

TEST(CdmTest, MalformedExamplesNameFileLineAndKey) {
  const fs::path dir = data_dir() / "ccsds-examples";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"CDM-missing-TCA.txt", ":6: TCA: missing from the header"},  // line 6 ends the header
      {"CDM-wrong-key-word.txt", ":6: WRONG_KEYWORD: unknown keyword"},
      {"CDM-missing-object2-state-vector.txt", ": OBJECT2 X: missing from this object's section"},
      {"CDM-covariance-wrong-entry-format.txt",
       ":65: OBJECT2 CRDOT_T: '-4.152E-02 this-is-not-a-number' is not"},
      {"CDMExample1InvalidTca.txt",
       ":5: TCA: '2010-04-31T22:37:52.618' is not a UTC epoch: day 31 does not exist"},
  };
  ASSERT_EQ(cases.size(), kMalformed.size());
  for (const auto& [file, expected] : cases) {
    const std::string message = error_of(dir / file);
    EXPECT_NE(message.find(file), std::string::npos) << message;
    EXPECT_NE(message.find(expected), std::string::npos) << message;
  }
  EXPECT_NE(error_of(dir / "no-such-file.cdm").find("cannot open"), std::string::npos);
}

TEST(CdmTest, ReadsStatesCovariancesAndEpochs) {
  const Cdm cdm = read_cdm_file((data_dir() / "ccsds-examples" / "CDMExample1.txt").string());
  EXPECT_EQ(cdm.version, "1.0");
  EXPECT_EQ(cdm.message_id, "201113719185");
  EXPECT_EQ(cdm.tca_utc, "2010-03-13T22:37:52.618");
  EXPECT_NEAR(cdm.tca_mjd2000, 3724.0 + (22 * 3600 + 37 * 60 + 52.618) / 86400.0, 1e-11);
  EXPECT_EQ(cdm.miss_distance_m, 715.0);
  const CdmObject& o1 = cdm.objects[0];
  EXPECT_EQ(o1.label, "OBJECT1");
  EXPECT_EQ(o1.name, "SATELLITE A");
  EXPECT_EQ(o1.ref_frame, "EME2000");
  EXPECT_DOUBLE_EQ(o1.state.position_m.x(), 2570097.065);
  EXPECT_DOUBLE_EQ(o1.state.velocity_mps.z(), -3526.774282);
  EXPECT_DOUBLE_EQ(o1.covariance_rtn(0, 0), 41.42);
  EXPECT_DOUBLE_EQ(o1.covariance_rtn(1, 0), -8.579);
  EXPECT_DOUBLE_EQ(o1.covariance_rtn(0, 1), -8.579);
  EXPECT_DOUBLE_EQ(o1.covariance_rtn(5, 5), 5.529e-5);
  EXPECT_DOUBLE_EQ(cdm.objects[1].covariance_rtn(2, 1), -758.88);
  EXPECT_FALSE(cdm.hbr_m().has_value());
  EXPECT_EQ(cdm.hbr_m(12.0), 12.0);
}

TEST(CdmTest, HardBodyRadiusSources) {
  const Cdm v2 = read_cdm_file((data_dir() / "ccsds-examples" / "CDMExample_issue_940.txt").string());
  EXPECT_EQ(v2.version, "2.0");
  EXPECT_EQ(v2.hbr_m(), 2.5);
  const Cdm alfano = read_cdm_file((data_dir() / "ccsds-examples" / "AlfanoTestCase01.cdm").string());
  EXPECT_EQ(alfano.hbr_m(), 15.0);
  const Cdm cara = read_cdm_file(
      (data_dir() / "cara" / "000020580_conj_000022015_20210315_212955_20210313_065123.cdm").string());
  EXPECT_EQ(cara.hbr_m(), 10.0);
}

TEST(CdmTest, ItrfStatesGainTheEarthsRotation) {
  const Cdm cdm = read_cdm_file((data_dir() / "ccsds-examples" / "ION_SCV8_vs_STARLINK_1233.txt").string());
  EXPECT_EQ(cdm.objects[0].ref_frame, "ITRF");
  EXPECT_NE(cdm.frame_note.find("omega x r"), std::string::npos);
  // Inertial speed of a LEO object exceeds its Earth-fixed speed in a prograde orbit.
  const CartesianState& s = cdm.objects[0].state;
  EXPECT_GT(s.velocity_mps.norm(), 7000.0);
  // The orbit it implies is a LEO orbit (specific energy of a ~6,900 km semi-major axis).
  const double mu = 3.986004418e14;
  const double a = 1.0 / (2.0 / s.position_m.norm() - s.velocity_mps.squaredNorm() / mu);
  EXPECT_NEAR(a, 6.91e6, 0.05e6);
}

TEST(CdmTest, MixedEarthFixedAndInertialFramesAreRejected) {
  std::ifstream in((data_dir() / "ccsds-examples" / "CDMExample1.txt").string(), std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  std::string mixed = text.str();
  const auto second = mixed.find("REF_FRAME", mixed.find("OBJECT2"));
  mixed.replace(mixed.find("EME2000", second), 7, "ITRF   ");
  try {
    parse_cdm(mixed, "mixed.cdm");
    FAIL();
  } catch (const CdmError& e) {
    EXPECT_NE(
        std::string(e.what()).find("mixed.cdm:51: OBJECT2 REF_FRAME: 'ITRF' while OBJECT1 is in 'EME2000'"),
        std::string::npos)
        << e.what();
  }
}

TEST(CdmTest, BadTextIsRejected) {
  const std::string header =
      "CCSDS_CDM_VERS = 1.0\nCREATION_DATE = 2010-03-12T22:31:12.000\nORIGINATOR = X\nMESSAGE_ID = 1\n"
      "TCA = 2010-03-13T22:37:52.618\n";
  EXPECT_THROW(parse_cdm(header, "t"), CdmError);  // no objects
  try {
    parse_cdm(header + "MISS_DISTANCE = 715 [km]\n", "t.cdm");
    FAIL();
  } catch (const CdmError& e) {
    EXPECT_NE(std::string(e.what()).find("t.cdm:6: MISS_DISTANCE: unit [km], expected [m]"),
              std::string::npos)
        << e.what();
  }
  try {
    parse_cdm(header + "TCA = 2010-03-13T22:37:52.618\n", "t.cdm");
    FAIL();
  } catch (const CdmError& e) {
    EXPECT_NE(std::string(e.what()).find("t.cdm:6: TCA: given twice"), std::string::npos) << e.what();
  }
  try {
    parse_cdm("CCSDS_CDM_VERS = 3.0\n", "t.cdm");
    FAIL();
  } catch (const CdmError& e) {
    EXPECT_NE(std::string(e.what()).find("version '3.0'"), std::string::npos) << e.what();
  }
  {  // a CDM cut inside its last number reads as another number: refused
    const std::string whole =
        read_text_file(data_dir() / "ccsds-examples" / "CDMExample1.txt").value();  // ends "... [m**2/s**2]"
    EXPECT_NO_THROW(parse_cdm(whole, "whole.cdm"));
    const std::string cut = whole.substr(0, whole.rfind("E-05"));
    try {
      parse_cdm(cut, "cut.cdm");
      FAIL();
    } catch (const CdmError& e) {
      EXPECT_NE(std::string(e.what()).find("CNDOT_NDOT: the file ends inside this number"), std::string::npos)
          << e.what();
    }
  }
  try {  // two radii: neither silently wins
    parse_cdm(header + "COMMENT HBR = 10 [m]\nCOMMENT HBR = 20 [m]\n", "t.cdm");
    FAIL();
  } catch (const CdmError& e) {
    EXPECT_NE(std::string(e.what()).find("t.cdm:7: COMMENT HBR: given a second time"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(parse_cdm(header + "X = 1 [km]\n", "t"), CdmError);  // object keyword in the header
  EXPECT_THROW(parse_cdm(header + "this line has no equals sign\n", "t"), CdmError);
}

// What no covariance holds is refused at its line (a negative CR_R once gave Pc 3.0e-6 "ok",
// the message's own is 6.1e-4); what Pc can remediate is read and reported by cdm_covariance_notes.
TEST(CdmTest, CovariancesThatAreNoneAreRefused) {
  const fs::path file = data_dir() / "cara" / "000020580_conj_000022015_20210315_212955_20210313_065123.cdm";
  const std::string whole = read_text_file(file).value();
  EXPECT_TRUE(cdm_covariance_notes(parse_cdm(whole, "whole.cdm")).empty());
  const auto refusal = [&](const std::string& key, const std::string& value) {
    std::string text = whole;
    const std::size_t at = text.find("= ", text.find("\n" + key + " ")) + 2;
    text.replace(at, text.find(' ', at) - at, value);
    try {
      parse_cdm(text, "edited.cdm");
    } catch (const CdmError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(refusal("CR_R", "-1.243818360065978013e+01")
                .find("edited.cdm:60: OBJECT1 CR_R: a variance cannot be negative"),
            std::string::npos)
      << refusal("CR_R", "-1.243818360065978013e+01");
  EXPECT_NE(refusal("CT_R", "1e9").find("edited.cdm:61: OBJECT1 CT_R: gives a correlation of"),
            std::string::npos)
      << refusal("CT_R", "1e9");
  // Pairwise correlations of 0.9, 0.9 and -0.9: each within [-1, 1], the whole not a covariance. The
  // reader accepts it (no entry is impossible), Pc and import refuse it, and say why.
  {
    std::string text = whole;
    const std::vector<std::pair<std::string, std::string>> edits = {{"CR_R", "1e6"},  {"CT_R", "9e5"},
                                                                    {"CT_T", "1e6"},  {"CN_R", "9e5"},
                                                                    {"CN_T", "-9e5"}, {"CN_N", "1e6"}};
    for (const auto& [key, value] : edits) {
      const std::size_t at = text.find("= ", text.find("\n" + key + " ")) + 2;
      text.replace(at, text.find(' ', at) - at, value);
    }
    const Cdm npd = parse_cdm(text, "npd.cdm");
    const Encounter e = encounter_from_cdm(npd, 10.0);
    EXPECT_EQ(e.covariance_status, PcStatus::kInvalid);
    EXPECT_EQ(evaluate_pc(PcMethod::kCircle, e).status, PcStatus::kInvalid);
    const std::vector<std::string> notes = cdm_covariance_notes(npd);
    ASSERT_FALSE(notes.empty());
    EXPECT_NE(notes.back().find("too far from one to clip"), std::string::npos) << notes.back();
    EXPECT_THROW(scenario_from_cdm(npd), CdmError);
  }
  // The CCSDS examples' velocity part is no covariance (a correlation of -1.44): read, and said.
  const Cdm example = read_cdm_file((data_dir() / "ccsds-examples" / "CDMExample1.txt").string());
  const std::vector<std::string> notes = cdm_covariance_notes(example);
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("OBJECT1: the 6x6 RTN covariance is not positive semi-definite (CRDOT_T gives a "
                          "correlation of -1.4356"),
            std::string::npos)
      << notes[0];
}

// docs/reference.md: CARA's 2-D Pc of three real conjunctions, end to end.
TEST(CdmTest, CaraConjunctionsEndToEnd) {
  const std::vector<std::pair<std::string, double>> cases = {
      {"000020580_conj_000022015_20210315_212955_20210313_065123.cdm", 6.1147913740654714e-4},
      {"000025994_conj_000037558_20210324_151047_20210323_154356.cdm", 2.1172782261112858e-2},
      {"000028485_conj_000044777_20220407_231108_20220406_140506.cdm", 2.3236846704222935e-3},
  };
  for (const auto& [file, reference] : cases) {
    const Cdm cdm = read_cdm_file((data_dir() / "cara" / file).string());
    const Encounter e = encounter_from_cdm(cdm, *cdm.hbr_m());
    const PcResult r = pc_circle(e.plane);
    EXPECT_EQ(r.status, PcStatus::kOk) << file;
    EXPECT_NEAR(r.pc, reference, 1e-10 * reference) << file;
  }
}

}  // namespace
}  // namespace cambench
