// cambench train and q-values: the model and its tables, seeds and evaluation, bad input refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "cli_test_support.h"

namespace cambench::cli_test {
namespace {

// The text of a model file from "state_dict" to the next field ("training", sorted after it): the
// weights, without the provenance that names the date.
std::string weights_of(const std::string& model) {
  const auto a = model.find("\"state_dict\"");
  const auto b = model.find("\"training\"");
  return a == std::string::npos || b == std::string::npos ? std::string() : model.substr(a, b - a);
}

// cambench train: a model, training.csv beside it and checkpoints, the same files for the same seed;
// the model runs as drqn(model=...) in cambench run and answers cambench q-values.
TEST(TrainCommandTest, TrainRunAndQValues) {
  const std::string bank = temp_path("train_bank") + ".jsonl";
  ASSERT_EQ(run("generate --count 3 --seed 5 --param window_days=0.2 --out " + bank).exit_code, 0);
  const std::string spec = "'drqn(hidden=16,batch=4,unroll=4,learning_starts=1,train_every=1)'";
  const std::string a = temp_path("train_a"), b = temp_path("train_b");
  for (const std::string& dir : {a, b}) {
    const Result r =
        run("train --policy " + spec + " --bank " + bank +
            " --episodes 6 --seed 1 --checkpoint-every 3 --no-timings --quiet --out " + dir + "/model.json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const std::string training = slurp(a + "/training.csv");
  EXPECT_EQ(training.rfind(
                "episode,scenario_id,return,mean_loss,epsilon,steps,learning_steps,q_taken,discounted_return,"
                "burns,dv_mps,wall_s\n",
                0),
            0u);
  EXPECT_EQ(std::count(training.begin(), training.end(), '\n'), 7);
  EXPECT_EQ(training, slurp(b + "/training.csv"));
  const std::string model = slurp(a + "/model.json");
  EXPECT_NE(model.find("\"lstm.weight_ih_l0\": [["), std::string::npos);
  EXPECT_NE(model.find("\"initial_state\": \"zero\""), std::string::npos);
  EXPECT_FALSE(weights_of(model).empty());
  EXPECT_EQ(weights_of(model), weights_of(slurp(b + "/model.json")));
  EXPECT_TRUE(std::filesystem::exists(a + "/checkpoints/episode-000003.json"));
  EXPECT_FALSE(std::filesystem::exists(a + "/training.csv.partial"));

  const std::string out = temp_path("train_run");
  Result r = run("run --bank " + bank + " --policy 'drqn(model=" + a +
                 "/model.json)' --policy noop --quiet --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(slurp(out + "/provenance.json").find("greedy: epsilon 0"), std::string::npos);
  EXPECT_EQ(first_row_field(slurp(out + "/episodes.csv"), "status"), "ok");
  // A model trained on other features is refused before the run.
  r = run("run --bank " + bank + " --policy 'drqn(model=" + a + "/model.json)' --env feature_slots=2 --out " +
          out + "-other");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("was trained on other features"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out + "-other"));

  const std::string features = temp_path("features") + ".csv";
  {
    std::ofstream f(features);
    for (int row = 0; row < 2; ++row) {
      for (int k = 0; k < 43; ++k) f << (k ? "," : "") << 0.01 * (k + row);
      f << "\n";
    }
  }
  r = run("q-values --model " + a + "/model.json --input " + features);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 3);
  EXPECT_EQ(r.out.rfind("row,greedy_action,q0,q1,", 0), 0u);
  EXPECT_NE(r.out.find(",q624\n"), std::string::npos);
  {  // a first line with a number among bad fields is no header; an input without rows is an error
    const std::string odd = temp_path("features_odd") + ".csv";
    std::ofstream(odd) << "0.5,x\n";
    r = run("q-values --model " + a + "/model.json --input " + odd);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find(":1: field 2"), std::string::npos) << r.err;
    std::ofstream(odd) << "names,only\n\n";
    r = run("q-values --model " + a + "/model.json --input " + odd);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("no feature rows"), std::string::npos) << r.err;
  }
  std::ofstream(features, std::ios::app) << "1,2,3\n";
  r = run("q-values --model " + a + "/model.json --input " + features);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(features + ":3: 3 fields, the model takes 43 features"), std::string::npos) << r.err;
}

// Several training seeds (one folder each, seeds.csv) and greedy evaluation while training: seed S of a
// multi-seed training is the training with --seed S, and evaluating changes nothing of the training.
TEST(TrainCommandTest, TrainOverSeedsWithEvaluation) {
  const std::string bank = temp_path("seeds_bank") + ".jsonl";
  const std::string validation = temp_path("seeds_validation") + ".jsonl";
  ASSERT_EQ(run("generate --count 2 --seed 5 --param window_days=0.2 --out " + bank).exit_code, 0);
  ASSERT_EQ(run("generate --count 2 --seed 6 --param window_days=0.2 --out " + validation).exit_code, 0);
  const std::string spec = "'drqn(hidden=8,batch=4,unroll=4,learning_starts=1,train_every=1)'";
  const std::string common = "train --policy " + spec + " --bank " + bank +
                             " --episodes 4 --checkpoint-every 0 --no-timings --quiet ";
  const std::string multi = temp_path("seeds_multi"), single = temp_path("seeds_single");
  Result r = run(common + "--seeds 3:4 --eval-bank " + validation + " --eval-every 2 --out " + multi +
                 "/model.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("models in seed-3 .. seed-4/"), std::string::npos) << r.err;
  r = run(common + "--seed 4 --out " + single + "/model.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(slurp(multi + "/seed-4/training.csv"), slurp(single + "/training.csv"));
  EXPECT_EQ(weights_of(slurp(multi + "/seed-4/model.json")), weights_of(slurp(single + "/model.json")));
  EXPECT_FALSE(std::filesystem::exists(multi + "/model.json"));
  const std::string seeds = slurp(multi + "/seeds.csv");
  EXPECT_EQ(seeds.rfind("point,seed,model,final_return,final_loss,wall_s\n0,3,seed-3/model.json,", 0), 0u)
      << seeds;
  EXPECT_EQ(std::count(seeds.begin(), seeds.end(), '\n'), 3);
  // Evaluations before training and after episodes 2 and 4, on the 2 validation scenarios.
  const std::string eval = slurp(multi + "/seed-3/eval.csv");
  EXPECT_EQ(
      eval.rfind(
          "episode,return_mean,collision_rate,thresholds_met_rate,no_burn_rate,dv_mean_mps,da_mean_m\n0,", 0),
      0u)
      << eval;
  EXPECT_EQ(std::count(eval.begin(), eval.end(), '\n'), 4);
  EXPECT_NE(eval.find("\n4,"), std::string::npos);
  const std::string actions = slurp(multi + "/seed-3/eval_actions.csv");
  EXPECT_EQ(actions.rfind("episode,action,dv_r_mps,dv_t_mps,dv_n_mps,wait_days,decisions\n0,", 0), 0u)
      << actions;
  EXPECT_FALSE(std::filesystem::exists(multi + "/seed-3/eval.csv.partial"));
  // Both models in one run: one configuration row over them.
  const std::string run_dir = temp_path("seeds_run");
  r = run("run --bank " + validation + " --policy 'drqn(model=" + multi +
          "/seed-3/model.json)' --policy 'drqn(model=" + multi + "/seed-4/model.json)' --quiet --out " +
          run_dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string configurations = slurp(run_dir + "/configurations.csv");
  EXPECT_NE(configurations.find("/seed-*/model.json),2,4,"), std::string::npos) << configurations;
  // Bad combinations are usage errors.
  EXPECT_EQ(run(common + "--seeds 4:3 --out " + multi + "/m.json").exit_code, 2);
  EXPECT_EQ(run(common + "--seed 1 --seeds 1:2 --out " + multi + "/m.json").exit_code, 2);
  EXPECT_EQ(run(common + "--eval-bank " + validation + " --out " + multi + "/m.json").exit_code, 2);
  EXPECT_EQ(run(common + "--eval-every 2 --out " + multi + "/m.json").exit_code, 2);
  // A validation bank that cannot be read fails before any folder is made.
  const std::string fresh = temp_path("seeds_fresh");
  EXPECT_EQ(run(common + "--eval-bank " + fresh + "-none.jsonl --eval-every 1 --out " + fresh + "/m.json")
                .exit_code,
            1);
  EXPECT_FALSE(std::filesystem::exists(fresh));
}

TEST(TrainCommandTest, TrainRefusesBadInputAndSweeps) {
  const std::string bank = temp_path("sweep_bank") + ".jsonl";
  ASSERT_EQ(run("generate --count 2 --seed 6 --param window_days=0.1 --out " + bank).exit_code, 0);
  const std::string out = temp_path("sweep");
  const std::string common = " --bank " + bank + " --episodes 3 --quiet --out " + out + "/model.json";
  Result r = run("train --policy noop" + common);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("only drqn(...) is trained"), std::string::npos) << r.err;
  r = run("train --policy 'drqn(model=x.json)'" + common);
  EXPECT_EQ(r.exit_code, 2);
  r = run("train --policy 'drqn(lr=-1)'" + common);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("lr must be positive"), std::string::npos) << r.err;
  r = run("train --policy drqn --seed -1" + common);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--seed: must not be negative"), std::string::npos) << r.err;
  r = run("train --policy drqn --threads 0" + common);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--threads: must be in 1..256"), std::string::npos) << r.err;
  r = run("train --policy drqn --sweep lr" + common);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--sweep: 'lr' is not key=value1,value2"), std::string::npos) << r.err;
  r = run("train --policy drqn --sweep 'hiden=8,16'" + common);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown parameter 'hiden'"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));

  r = run(
      "train --policy 'drqn(hidden=8,batch=2,unroll=2,learning_starts=1)' --sweep 'lr=1e-3,1e-2;tau=0.1,1' "
      "--threads 2 --no-timings" +
      common);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string sweep = slurp(out + "/sweep.csv");
  EXPECT_EQ(sweep.rfind("point,lr,tau,policy,final_return,final_loss,wall_s\n0,1e-3,0.1,", 0), 0u) << sweep;
  EXPECT_EQ(std::count(sweep.begin(), sweep.end(), '\n'), 5);
  EXPECT_TRUE(std::filesystem::exists(out + "/sweep/3/model.json"));
  EXPECT_TRUE(std::filesystem::exists(out + "/model.json"));
  EXPECT_TRUE(std::filesystem::exists(out + "/training.csv"));
}

}  // namespace
}  // namespace cambench::cli_test
