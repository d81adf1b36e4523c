// Model files: what is written loads back to the same network, and a malformed file is refused
// naming the file, the field and the row.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // Eigen's AVX-512 code, see lstm_q_network.cpp
#endif

#include "cambench/drqn/model_file.h"

#include <gtest/gtest.h>

#include "cambench/base/random.h"
#include "cambench/drqn/drqn.h"

namespace cambench::drqn {
namespace {

std::string error_of(const std::string& text) {
  try {
    DrqnModel::parse(text, "m.json");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(DrqnModelFileTest, RoundTripGivesTheSameQValues) {
  const auto p = LstmQParameters<float>::initial(6, 8, kDiscreteActionCount, 3);
  const EnvironmentOptions env = EnvironmentOptions::preset_by_name("paper");
  DrqnModel model = DrqnModel::parse(model_file_text(p, env, DrqnOptions{}, ""), "m.json");
  EXPECT_EQ(model.input_size(), 6);
  EXPECT_EQ(model.hidden_size(), 8);
  EXPECT_TRUE(model.feature_mismatch(env).empty());
  EnvironmentOptions other = env;
  other.feature_slots = 2;
  EXPECT_EQ(model.feature_mismatch(other), "feature_slots=2 (trained with 3)");
  LstmState<float> state = LstmState<float>::zeros(8, 1);
  Random r(4);
  for (int t = 0; t < 5; ++t) {
    std::vector<double> x(6);
    MatrixX<float> xf(6, 1);
    for (int k = 0; k < 6; ++k) xf(k, 0) = static_cast<float>(x[static_cast<std::size_t>(k)] = r.normal());
    lstm_step(p, xf, &state);
    const MatrixX<float> q = head_forward<float>(p, state.h);
    const std::vector<float>& loaded = model.step(x);
    for (int a = 0; a < kDiscreteActionCount; ++a) EXPECT_EQ(loaded[static_cast<std::size_t>(a)], q(a, 0));
  }
  EXPECT_THROW(model.step(std::vector<double>(5)), std::invalid_argument);
}

TEST(DrqnModelFileTest, MalformedFilesNameTheFieldAndRow) {
  const auto p = LstmQParameters<float>::initial(2, 3, kDiscreteActionCount, 3);
  const std::string good = model_file_text(p, EnvironmentOptions{}, DrqnOptions{}, "");
  EXPECT_EQ(error_of(good), "");
  EXPECT_EQ(error_of("{").rfind("m.json: not JSON", 0), 0u);
  EXPECT_EQ(error_of(replaced(good, "cambench.drqn/1", "cambench.drqn/9")),
            "m.json: field 'schema' must be \"cambench.drqn/1\"");
  EXPECT_EQ(error_of(replaced(good, "\"head.bias\"", "\"head.bais\"")),
            "m.json: field 'state_dict.head.bias' is missing");
  EXPECT_EQ(error_of(replaced(good, "\"hidden_size\": 3", "\"hidden_size\": 4")),
            "m.json: field 'state_dict.lstm.weight_ih_l0' must have shape [16 x 2]");
  // The first row of weight_hh_l0 (3 numbers) with a string in it.
  const auto row = good.find("[[", good.find("\"lstm.weight_hh_l0\""));
  std::string bad = good;
  bad.replace(row + 2, good.find(',', row) - row - 2, "\"x\"");
  const std::string expected =
      "m.json: field 'state_dict.lstm.weight_hh_l0' row 0: expected 3 finite numbers within float's range "
      "(shape [12 x 3])";
  EXPECT_EQ(error_of(bad), expected);
  // A finite double that overflows float (the network's type) is refused the same way.
  bad = good;
  bad.replace(row + 2, good.find(',', row) - row - 2, "1e39");
  EXPECT_EQ(error_of(bad), expected);
  bad.replace(row + 2, 4, "3e38");  // within float's range: loads
  EXPECT_EQ(error_of(bad), "");
  EXPECT_EQ(error_of(replaced(good, "\"count\": 2", "\"count\": 3")),
            "m.json: field 'features.count' differs from architecture.input_size");
}

}  // namespace
}  // namespace cambench::drqn
