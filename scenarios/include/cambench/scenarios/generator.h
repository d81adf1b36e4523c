// The paper's retrograde-reconstruction generator (design §10): a protected object on a random LEO
// orbit and debris planted on collision courses with it at random times in the window, then carried
// back to the epoch with the scenario's force model.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "cambench/scenarios/scenario.h"

namespace cambench {

// Every parameter can be set by name (`cambench generate --param n_debris=5`).
struct GeneratorOptions {
  // Space Navigator's defaults.
  double n_debris = 3;
  double window_days = 1.0;
  double pos_sigma_m = 0.0;       // debris position scatter about the protected position at tc
  double vel_ratio_sigma = 0.05;  // debris speed = protected speed x N(1, vel_ratio_sigma)
  double i_t_rad = 0.5;           // encounter angle theta kept this far from 0 and pi
  // The protected object: a ~ U(a_min, a_max), e ~ U(0, e_max), angles ~ U(0, 2 pi).
  double a_min_m = 7.0e6;
  double a_max_m = 8.0e6;
  double e_max = 0.003;
  double radius_min_m = 0.3;
  double radius_max_m = 55.0;
  double fuel_mps = 10.0;
  double debris_radius_min_m = 0.05;
  double debris_radius_max_m = 1.0;
  double epoch_mjd2000 = 6600.0;
  // 1: the Earth is solid; a debris whose orbit would pass below perigee_floor_m is drawn again
  // (the speed ratio's distribution is then truncated). 0: Space Navigator's point-mass Earth, kept.
  double surface_impacts = 1;
  double perigee_floor_m = 6378136.3 + 100e3;
  // 1: n_debris, window_days, pos_sigma_m, vel_ratio_sigma, i_t_rad drawn per scenario from
  // {1..5}, U(0.5, 2), U(0, 3000), U(0, 0.1), U(0.2, 0.8) (design §14's mixed threats and non-threats).
  double randomised = 0;
  std::string force_model = "j2";

  // Throws std::invalid_argument naming the parameter and listing the valid names.
  void set(const std::string& name, const std::string& value);
  static std::vector<std::string> parameter_names();
  std::vector<std::pair<std::string, double>> numeric_parameters() const;  // fixed order
  bool IsValid(std::string* error) const;
};

inline constexpr const char* kGeneratorName = "cambench.retrograde/2";
// The most scenarios one call makes (they are held in memory: about 1.5 KB each).
inline constexpr std::int64_t kMaxGeneratedScenarios = 1'000'000;

// Version 2 integrates the objects of 256 consecutive scenarios in shared CVODE states (version 1:
// each object alone); the random draws are those of version 1 and the states agree to centimetres.
//
// Scenario `index` of the bank of `master_seed`. Its random numbers come from
// derive_seed(master_seed, index, .) and its objects are integrated together with those of the other
// scenarios of its batch (indices 256 m .. 256 m + 255), so it depends on neither the bank's size nor
// the thread count. Computes the whole batch: use generate_bank for more than one scenario.
Scenario generate_scenario(const GeneratorOptions& options, std::uint64_t master_seed, std::int64_t index);

// The first `count` scenarios of the bank, the same as generate_scenario's, on `threads` workers.
std::vector<Scenario> generate_bank(const GeneratorOptions& options, std::uint64_t master_seed,
                                    std::int64_t count, int threads = 1);

}  // namespace cambench
