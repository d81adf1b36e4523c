// Every random stream of cambench, by purpose: the third argument of derive_seed(master, index,
// purpose). Listed in one place so that two streams never share a purpose by accident and a reader sees
// what each seed feeds. The values are part of the results: changing one changes every bank or CSV
// that stream touches.
#pragma once

#include <cstdint>

namespace cambench::seed_purpose {

// The scenario generator (master: the bank's seed; index: the scenario's).
inline constexpr std::uint64_t kScenario = 0;              // a scenario's draws
inline constexpr std::uint64_t kRandomisedParameters = 1;  // the randomised mode's parameters
inline constexpr std::uint64_t kDebrisBase = 100;          // + k: debris k's draws

// An episode (master: the run's seed; index: the scenario id's FNV-1a hash).
inline constexpr std::uint64_t kEpisodeNoise = 0x6e6f697365;     // "noise": Environment::reset's seed
inline constexpr std::uint64_t kEpisodePolicy = 0x706f6c696379;  // "policy": EpisodeInfo::seed

// The environment (master: the episode's noise seed).
inline constexpr std::uint64_t kObservationBias = 1;   // index 0: each debris' epistemic bias
inline constexpr std::uint64_t kObservationNoise = 2;  // index: the decision

// The Python VectorEnv (master: the seed given to reset; index: the sub-environment): the scenarios
// and noise seeds each sub-environment draws.
inline constexpr std::uint64_t kVectorEnvStream = 0x7665637465726e76ULL;  // "vecternv"

// Policies (master: EpisodeInfo::seed; index: the decision).
inline constexpr std::uint64_t kCemSamples = 0x63656d;      // "cem"
inline constexpr std::uint64_t kNloptRestartBase = 0;       // + the restart's number
inline constexpr std::uint64_t kRandomPolicy = 0x72616e64;  // "rand": the random control's draws (index 0)

// DRQN training (master: the training seed; index: the episode, or 0).
inline constexpr std::uint64_t kDrqnInit = 0x696e6974;      // "init": initial weights
inline constexpr std::uint64_t kDrqnNoise = kEpisodeNoise;  // episode e's observation noise
inline constexpr std::uint64_t kDrqnExplore = 0x6578706c;   // "expl": episode e's exploration
inline constexpr std::uint64_t kDrqnReplay = 0x7265706c;    // "repl": replay sampling
inline constexpr std::uint64_t kDrqnOrder = 0x6f72646572;   // "order": pass p's shuffle of the bank

}  // namespace cambench::seed_purpose
