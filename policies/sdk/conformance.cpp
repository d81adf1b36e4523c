#include "cambench/policies/conformance.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "cambench/env/environment.h"
#include "cambench/policies/episode.h"
#include "cambench/scenarios/generator.h"

namespace cambench {

namespace {

// Short scenarios with 1, 5 and 0 debris (planted hits, so that planners act).
const std::vector<Scenario>& conformance_scenarios() {
  static const std::vector<Scenario> bank = [] {
    std::vector<Scenario> out;
    for (const char* n : {"1", "5"}) {
      GeneratorOptions o;
      o.set("window_days", "0.1");
      o.set("n_debris", n);
      o.set("pos_sigma_m", "200");
      out.push_back(generate_scenario(o, 17, static_cast<std::int64_t>(out.size())));
    }
    Scenario alone = out.front();
    alone.id = "alone";
    alone.objects.resize(1);
    out.push_back(alone);
    return out;
  }();
  return bank;
}

// A policy seen through a wrapper that fills Observation::truth with nonsense before each decision.
class PoisonedTruth final : public Policy {
 public:
  explicit PoisonedTruth(std::unique_ptr<Policy> inner) : inner_(std::move(inner)) {}
  ObservationNeeds needs() const override { return inner_->needs(); }
  void reset(const EpisodeInfo& info) override { inner_->reset(info); }
  Action act(const Observation& observation) override {
    Observation poisoned = observation;
    poisoned.truth = std::vector<CartesianState>(observation.debris.size() + 1,
                                                 CartesianState{Vec3(1, 2, 3), Vec3(4, 5, 6)});
    return inner_->act(poisoned);
  }

 private:
  std::unique_ptr<Policy> inner_;
};

struct Trace {
  std::vector<Action> actions;
  EpisodeOutcome outcome;
  std::vector<std::string> problems;  // actions that are not finite or ask for more than the fuel left
};

std::string where(const std::string& preset, const Scenario& s, std::uint64_t seed) {
  return "scenario '" + s.id + "' (preset " + preset + ", seed " + std::to_string(seed) + ")";
}

// One episode as the runner plays it (play_episode, the runner's seeds for (scenario, seed)).
Trace drive(const PolicyRegistry& registry, const std::string& spec, const Scenario& scenario,
            std::uint64_t seed, const std::string& preset, bool poisoned_truth) {
  Environment env(EnvironmentOptions::preset_by_name(preset));
  std::unique_ptr<Policy> policy = registry.make(spec);
  if (poisoned_truth) policy = std::make_unique<PoisonedTruth>(std::move(policy));
  Trace trace;
  EpisodeHooks hooks;
  hooks.on_decision = [&](const Observation& obs, const Action& a, const Environment&) {
    const std::string at = where(preset, scenario, seed) + ", decision " + std::to_string(obs.decision);
    if (!(a.dv_mps.allFinite() && std::isfinite(a.wait_s)))
      trace.problems.push_back(at + ": the action is not finite");
    if (a.dv_mps.norm() > obs.fuel_left_mps + 1e-12) {
      std::ostringstream m;
      m << at << ": asks for " << a.dv_mps.norm() << " m/s with " << obs.fuel_left_mps << " m/s of fuel left";
      trace.problems.push_back(m.str());
    }
    trace.actions.push_back(a);
  };
  trace.outcome =
      *play_episode(env, *policy, scenario, EpisodeSeeds::for_scenario(scenario.id, seed), hooks).outcome;
  return trace;
}

bool same_actions(const Trace& a, const Trace& b, bool wait_too) {
  if (a.actions.size() != b.actions.size()) return false;
  for (std::size_t k = 0; k < a.actions.size(); ++k) {
    if (a.actions[k].dv_mps != b.actions[k].dv_mps) return false;
    if (wait_too && a.actions[k].wait_s != b.actions[k].wait_s) return false;
  }
  return true;
}

void check(const PolicyRegistry& registry, const std::string& spec, ConformanceCheck c,
           std::vector<std::string>* problems) {
  const std::vector<Scenario>& bank = conformance_scenarios();
  switch (c) {
    case ConformanceCheck::kValidActions:
      for (const char* preset : {"paper", "space-navigator"}) {
        for (const Scenario& s : bank) {
          const Trace t = drive(registry, spec, s, 3, preset, false);
          problems->insert(problems->end(), t.problems.begin(), t.problems.end());
          const std::string at = where(preset, s, 3);
          if (t.outcome.infeasible_actions != 0)
            problems->push_back(at + ": " + std::to_string(t.outcome.infeasible_actions) +
                                " infeasible burn(s)");
          if (t.outcome.dv_mps > s.objects[0].fuel_mps + 1e-9)
            problems->push_back(at + ": used more than the fuel");
          if (t.outcome.n_decisions < 1) problems->push_back(at + ": made no decision");
        }
      }
      return;
    case ConformanceCheck::kDeterministic: {
      const Trace a = drive(registry, spec, bank[1], 5, "paper", false);
      const Trace b = drive(registry, spec, bank[1], 5, "paper", false);
      if (!same_actions(a, b, true) || a.outcome.reward.total != b.outcome.reward.total)
        problems->push_back(where("paper", bank[1], 5) + ": two plays gave different actions or returns");
      return;
    }
    case ConformanceCheck::kTruthOnlyWhenAsked: {
      if (registry.make(spec)->needs().truth) return;  // an oracle, labelled as such in every output
      const Trace plain = drive(registry, spec, bank[1], 8, "paper", false);
      const Trace poisoned = drive(registry, spec, bank[1], 8, "paper", true);
      if (!same_actions(plain, poisoned, false))
        problems->push_back(
            where("paper", bank[1], 8) +
            ": acts differently when Observation::truth changes, without asking for the truth");
      return;
    }
  }
}

// One episode of a scripted policy: waits of a hundredth of a day, and with `burn` a small radial burn
// at each of the first three decisions. What it saw and earned.
struct Scripted {
  std::vector<Observation> observations;        // with their features
  std::vector<std::vector<Vec6>> debris_error;  // per decision: observed minus true, per debris
  std::vector<double> rewards;
  EpisodeOutcome outcome;
};

Scripted play_scripted(Environment& env, const Scenario& scenario, std::uint64_t seed, bool burn) {
  Scripted out;
  env.reset(scenario, seed);
  for (int decision = 0; !env.done(); ++decision) {
    if (decision > 100000) throw std::runtime_error("the episode does not end");
    Observation obs = env.observation();
    obs.features = env.features(obs);
    const std::vector<CartesianState> truth = env.truth();
    std::vector<Vec6> error;
    for (std::size_t k = 0; k < obs.debris.size(); ++k)
      error.emplace_back(obs.debris[k].state.as_vector() - truth[k + 1].as_vector());
    out.debris_error.push_back(std::move(error));
    Action a;
    a.wait_s = 864.0;
    if (burn && decision < 3 && obs.fuel_left_mps >= 0.01) a.dv_mps = Vec3(0.01, 0.0, 0.0);
    out.observations.push_back(std::move(obs));
    out.rewards.push_back(env.step(a).reward);
  }
  out.outcome = env.outcome();
  return out;
}

bool same_observation(const Observation& a, const Observation& b) {
  if (a.time_s != b.time_s || a.features != b.features || a.debris.size() != b.debris.size()) return false;
  if (a.protected_object.state.as_vector() != b.protected_object.state.as_vector()) return false;
  for (std::size_t k = 0; k < a.debris.size(); ++k) {
    if (a.debris[k].state.as_vector() != b.debris[k].state.as_vector() ||
        a.debris[k].covariance != b.debris[k].covariance)
      return false;
  }
  return true;
}

bool same_play(const Scripted& a, const Scripted& b) {
  if (a.observations.size() != b.observations.size() || a.rewards != b.rewards) return false;
  for (std::size_t k = 0; k < a.observations.size(); ++k) {
    if (!same_observation(a.observations[k], b.observations[k])) return false;
  }
  return a.outcome.reward.total == b.outcome.reward.total && a.outcome.pc_total == b.outcome.pc_total &&
         a.outcome.dv_mps == b.outcome.dv_mps;
}

void check_environment(const EnvironmentOptions& options, EnvironmentCheck c,
                       std::vector<std::string>* problems) {
  const std::uint64_t seed = 4;
  for (const Scenario& s : conformance_scenarios()) {
    Environment env(options);
    const std::string at = where(options.preset, s, seed);
    switch (c) {
      case EnvironmentCheck::kResetReproducible: {
        const Scripted first = play_scripted(env, s, seed, true);
        const Scripted again = play_scripted(env, s, seed, true);
        Environment fresh(options);
        const Scripted other = play_scripted(fresh, s, seed, true);
        if (!same_play(first, again)) problems->push_back(at + ": a second reset gives another episode");
        if (!same_play(first, other)) problems->push_back(at + ": a fresh environment gives another episode");
        break;
      }
      case EnvironmentCheck::kNoiseIndependentOfPolicy: {
        const Scripted coast = play_scripted(env, s, seed, false);
        const Scripted burn = play_scripted(env, s, seed, true);
        const std::size_t n = std::min(coast.debris_error.size(), burn.debris_error.size());
        for (std::size_t d = 0; d < n; ++d) {
          for (std::size_t k = 0; k < coast.debris_error[d].size(); ++k) {
            // The truth is integrated with the protected object, whose burns move CVODE's steps: the
            // debris' true states agree to the integration's tolerance, not to the bit.
            const Vec6 diff = coast.debris_error[d][k] - burn.debris_error[d][k];
            if (diff.head<3>().norm() > 1e-3 || diff.tail<3>().norm() > 1e-6) {
              problems->push_back(at + ", decision " + std::to_string(d) + ", debris " + std::to_string(k) +
                                  ": the observation's error depends on the policy's burns");
              return;
            }
          }
        }
        break;
      }
      case EnvironmentCheck::kFiniteFeatures: {
        const Scripted play = play_scripted(env, s, seed, true);
        for (const Observation& obs : play.observations) {
          bool finite = static_cast<int>(obs.features.size()) == env.feature_count();
          for (double f : obs.features) finite = finite && std::isfinite(f);
          if (!finite) {
            problems->push_back(at + ", decision " + std::to_string(obs.decision) +
                                ": features that are not finite or not feature_count() of them");
            break;
          }
        }
        break;
      }
      case EnvironmentCheck::kRewardsSumToReturn: {
        const Scripted play = play_scripted(env, s, seed, true);
        double sum = 0.0;
        for (double r : play.rewards) sum += r;
        const double total = play.outcome.reward.total;
        if (sum != play.outcome.shaped_return)
          problems->push_back(at + ": the step rewards do not add up to the shaped return");
        if (!(std::abs(sum - total) <= 1e-9 * std::max(1.0, std::abs(total))))
          problems->push_back(at + ": the step rewards add up to " + std::to_string(sum) +
                              ", the reward is " + std::to_string(total));
        break;
      }
    }
  }
}

}  // namespace

const char* to_string(ConformanceCheck check) {
  switch (check) {
    case ConformanceCheck::kValidActions:
      return "valid-actions";
    case ConformanceCheck::kDeterministic:
      return "deterministic";
    case ConformanceCheck::kTruthOnlyWhenAsked:
      return "truth-only-when-asked";
  }
  return "?";
}

const char* to_string(EnvironmentCheck check) {
  switch (check) {
    case EnvironmentCheck::kResetReproducible:
      return "reset-reproducible";
    case EnvironmentCheck::kNoiseIndependentOfPolicy:
      return "noise-independent-of-policy";
    case EnvironmentCheck::kFiniteFeatures:
      return "finite-features";
    case EnvironmentCheck::kRewardsSumToReturn:
      return "rewards-sum-to-return";
  }
  return "?";
}

std::vector<std::string> environment_conformance_problems(const EnvironmentOptions& options,
                                                          EnvironmentCheck check) {
  std::vector<std::string> problems;
  try {
    check_environment(options, check, &problems);
  } catch (const std::exception& e) {
    problems.push_back(std::string("the environment failed: ") + e.what());
  }
  return problems;
}

std::vector<std::string> conformance_problems(const PolicyRegistry& registry, const std::string& spec,
                                              ConformanceCheck check) {
  std::vector<std::string> problems;
  try {
    cambench::check(registry, spec, check, &problems);
  } catch (const std::exception& e) {
    problems.push_back(std::string("the policy failed: ") + e.what());
  }
  return problems;
}

}  // namespace cambench
