// Writes the seed inputs that are not published files: a few generated bank lines, spec strings, a
// small DRQN model file and feature rows for it. Made by the code under test, so they stay current.
// Usage: cambench_fuzz_seeds DIR (creates DIR/bank_line, DIR/spec, DIR/drqn_model, DIR/q_values).
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "cambench/drqn/drqn.h"
#include "cambench/drqn/lstm_q_network.h"
#include "cambench/drqn/model_file.h"
#include "cambench/env/environment.h"
#include "cambench/scenarios/generator.h"
#include "cambench/scenarios/scenario.h"

namespace fs = std::filesystem;

namespace {

void write(const fs::path& dir, const std::string& name, const std::string& text) {
  fs::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary) << text;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace cambench;
  if (argc != 2) {
    std::cerr << "usage: cambench_fuzz_seeds DIR\n";
    return 2;
  }
  const fs::path root = argv[1];
  GeneratorOptions options;
  const std::vector<Scenario> bank = generate_bank(options, 7, 3);
  for (std::size_t k = 0; k < bank.size(); ++k)
    write(root / "bank_line", "generated-" + std::to_string(k) + ".jsonl",
          scenario_to_json_line(bank[k]) + "\n");
  const std::vector<std::string> specs = {"noop",
                                          "threshold(pc=1e-4,dv=0.1,direction=-T)",
                                          "nlopt(algorithm=LN_COBYLA,objective=min-fuel)",
                                          "drqn(model=m.json,q_max=0,q_init=-1)",
                                          "j2+drag(cd=2.2,area_to_mass=0.01)",
                                          "zonal(degree=4)",
                                          "cem(samples=64, elite = 8)",
                                          "-1.5e-300",
                                          "9223372036854775807"};
  for (std::size_t k = 0; k < specs.size(); ++k) write(root / "spec", "spec-" + std::to_string(k), specs[k]);
  const auto p = drqn::LstmQParameters<float>::initial(3, 4, kDiscreteActionCount, 1);
  write(root / "drqn_model", "small.json", drqn::model_file_text(p, EnvironmentOptions{}, DrqnOptions{}, ""));
  write(root / "q_values", "rows.csv", "a,b,c\n0.5,1,2\n-1e3,0,3.25\n\n1,1,1\n");
  return 0;
}
