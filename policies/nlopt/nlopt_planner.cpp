// nlopt: the receding-horizon planner of design §13. At each risky decision it chooses, for each
// candidate burn epoch, the delta-v that maximises the predicted reward (objective=reward) or that
// needs the least fuel for a predicted Pc below `pc` within the deviation thresholds
// (objective=min-fuel), with any NLopt algorithm; the prediction is linear in the burn through the
// state-transition matrix (BurnEvaluator), and the chosen burn is re-checked through the full dynamics.
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <stdexcept>

#include "builtin_entries.h"
#include "cambench/base/format.h"
#include "cambench/base/random.h"
#include "cambench/base/spec_string.h"
#include "cambench/env/seed_purposes.h"
#include "planning.h"

namespace cambench {

namespace {

nlopt::algorithm algorithm_by_name(const std::string& name, const char* parameter) {
  const int a = nlopt_algorithm_from_string(name.c_str());
  if (a < 0) {
    std::vector<std::string> names;
    names.reserve(NLOPT_NUM_ALGORITHMS);
    for (int k = 0; k < NLOPT_NUM_ALGORITHMS; ++k)
      names.emplace_back(nlopt_algorithm_to_string(static_cast<nlopt_algorithm>(k)));
    throw std::invalid_argument(std::string("policy 'nlopt': parameter '") + parameter +
                                "': unknown algorithm " + quoted_value(name) +
                                " (valid: " + join_names(names) + ")");
  }
  return static_cast<nlopt::algorithm>(a);
}

struct Problem {
  std::function<double(const Vec3&)> f;
  int evaluations = 0;
};

// NLopt's callback: the objective, with central differences where the algorithm wants a gradient.
double call(const std::vector<double>& x, std::vector<double>& grad, void* data) {
  auto& p = *static_cast<Problem*>(data);
  const Vec3 v(x[0], x[1], x[2]);
  ++p.evaluations;
  if (!grad.empty()) {
    constexpr double h = 1e-6;
    for (int i = 0; i < 3; ++i) {
      Vec3 a = v, b = v;
      a[i] += h;
      b[i] -= h;
      grad[static_cast<std::size_t>(i)] = (p.f(a) - p.f(b)) / (2 * h);
    }
  }
  return p.f(v);
}

class NloptPlanner final : public RecedingHorizonPlanner {
 public:
  NloptPlanner(PlannerSchedule schedule, bool truth, nlopt::algorithm algorithm,
               std::optional<nlopt::algorithm> local, bool min_fuel, double pc, int budget, double max_dv,
               int starts, bool limit_deviations)
      : RecedingHorizonPlanner(schedule, truth),
        starts_(starts),
        limit_deviations_(limit_deviations),
        algorithm_(algorithm),
        local_(local),
        min_fuel_(min_fuel),
        pc_(pc),
        budget_(budget),
        max_dv_(max_dv) {}

 protected:
  Plan optimise(const BurnEvaluator& e, const Observation& obs) override {
    Plan best;
    double best_score = -std::numeric_limits<double>::infinity();
    bool any_feasible = false;
    const int per_epoch = std::max(8, budget_ / e.burn_time_count());
    for (int k = 0; k < e.burn_time_count(); ++k) {
      const double fuel = obs.fuel_left_mps;
      const auto f = [&, k](const Vec3& dv) { return objective(e, k, fuel, dv); };
      const Vec3 x = search_from_starts(f, k, per_epoch, fuel);
      const double reward = score(e, k, x);
      if (min_fuel_) {
        const bool feasible = f(x) - x.squaredNorm() <= 1e-12;
        if (feasible && (!any_feasible || x.norm() < best.dv.norm())) {
          best = {k, x, reward};
          any_feasible = true;
          continue;
        }
        if (any_feasible) continue;
      }
      const double score = -f(x);
      if (score > best_score) {
        best = {k, x, reward};
        best_score = score;
      }
    }
    return best;
  }

 private:
  // The search objective (minimised) of a burn dv at burn time k. min-fuel: |dv|^2 plus a steep
  // penalty on each violated constraint (log10 Pc over its target, deviations over their thresholds,
  // fuel), so that every NLopt algorithm, constrained or not, can take it.
  double objective(const BurnEvaluator& e, int k, double fuel, const Vec3& dv) const {
    double pc_excess = 0.0;  // with belief: the expected excess of the final Pc over its threshold
    // (min-fuel keeps the predicted Pc as its constraint and adds a bound on the exceedance)
    const RewardValues v = e.predict_expected(k, dv, schedule().belief && !min_fuel_ ? &pc_excess : nullptr);
    if (!min_fuel_) {
      // The predicted reward (with belief, expected), with plans that meet every (margin-tightened)
      // threshold ranked first (kExcessWeight).
      double excess = pc_excess;
      for (int c = 0; c < kRewardComponentCount; ++c) {
        excess += std::max(
            0.0, v[static_cast<std::size_t>(c)] / e.thresholds().values[static_cast<std::size_t>(c)] - 1.0);
      }
      return -(evaluate_reward(v, e.thresholds()).total - kPastThresholdSlope * pc_excess) +
             kExcessWeight * excess + 1e3 * std::pow(std::max(0.0, dv.norm() - fuel), 2);
    }
    double violation = std::max(0.0, std::log10(std::max(v[0], 1e-300)) - std::log10(pc_));
    for (int c = static_cast<int>(RewardComponent::kA); limit_deviations_ && c < kRewardComponentCount; ++c) {
      violation += std::max(
          0.0, v[static_cast<std::size_t>(c)] / e.thresholds().values[static_cast<std::size_t>(c)] - 1.0);
    }
    if (schedule().belief) {
      const double p = e.predicted_exceedance(k, dv);
      violation += std::max(0.0, std::log10(std::max(p, 1e-300)) - std::log10(schedule().risk));
    }
    violation += std::max(0.0, dv.norm() - fuel);
    return dv.squaredNorm() + 1e3 * violation * violation + 10.0 * violation;
  }

  // Multi-start: the best `starts` points of a coarse scan (+-R, +-T, +-N at 0.1, 0.5, 2, 5 m/s, within
  // the bounds) seed the algorithm, so that a local method is not held by the side of the encounter it
  // happened to start on. Returns the best point found, within the fuel left.
  Vec3 search_from_starts(const std::function<double(const Vec3&)>& f, int k, int per_epoch, double fuel) {
    std::vector<std::pair<double, Vec3>> scan;
    for (double size : {0.1, 0.5, 2.0, 5.0}) {
      for (int axis = 0; axis < 3; ++axis) {
        for (double sign : {1.0, -1.0}) {
          Vec3 dv = Vec3::Zero();
          dv[axis] = sign * std::min(size, max_dv_);
          scan.emplace_back(f(dv), dv);
        }
      }
    }
    std::stable_sort(scan.begin(), scan.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    const int n_starts = std::min<int>(starts_, static_cast<int>(scan.size()));
    const int per_start = std::max(4, (per_epoch - static_cast<int>(scan.size())) / n_starts);
    Vec3 x = scan.front().second;
    double fx = scan.front().first;
    for (int s = 0; s < n_starts; ++s) {
      Vec3 y = search(f, algorithm_, local_ ? per_start * 3 / 4 : per_start,
                      scan[static_cast<std::size_t>(s)].second, k);
      if (local_) y = search(f, *local_, per_start - per_start * 3 / 4, y, k);
      if (y.norm() > fuel) y *= fuel / y.norm();
      const double fy = f(y);
      if (fy < fx) {
        x = y;
        fx = fy;
      }
    }
    if (x.norm() > fuel) x *= fuel / x.norm();
    return x;
  }

  Vec3 search(const std::function<double(const Vec3&)>& objective, nlopt::algorithm algorithm,
              int evaluations, const Vec3& start, int epoch) {
    nlopt::opt opt(algorithm, 3);
    opt.set_lower_bounds(std::vector<double>(3, -max_dv_));
    opt.set_upper_bounds(std::vector<double>(3, max_dv_));
    opt.set_maxeval(evaluations);
    opt.set_xtol_abs(1e-5);  // 10 um/s: well below any burn that matters
    Problem problem{objective};
    opt.set_min_objective(&call, &problem);
    if (algorithm == nlopt::AUGLAG || algorithm == nlopt::AUGLAG_EQ || algorithm == nlopt::G_MLSL ||
        algorithm == nlopt::G_MLSL_LDS) {
      nlopt::opt inner(nlopt::LN_COBYLA, 3);
      inner.set_xtol_abs(1e-5);
      opt.set_local_optimizer(inner);
    }
    opt.set_initial_step(std::vector<double>(3, std::min(0.05, max_dv_)));
    // Stochastic algorithms draw from NLopt's generator: seed it per episode, decision and epoch.
    nlopt::srand(derive_seed(info().seed, static_cast<std::uint64_t>(decision()),
                             seed_purpose::kNloptRestartBase + static_cast<std::uint64_t>(epoch)));
    std::vector<double> x{start[0], start[1], start[2]};
    for (double& xi : x) xi = std::clamp(xi, -max_dv_, max_dv_);
    double value = 0.0;
    try {
      opt.optimize(x, value);
    } catch (const nlopt::roundoff_limited&) {
      // the best point so far is in x
    } catch (const nlopt::forced_stop&) {
    }
    return Vec3(x[0], x[1], x[2]);
  }

  int starts_;
  bool limit_deviations_;
  nlopt::algorithm algorithm_;
  std::optional<nlopt::algorithm> local_;
  bool min_fuel_;
  double pc_;
  int budget_;
  double max_dv_;
};

}  // namespace

PolicyInfo nlopt_policy_info() {
  using T = PolicyParameter::Type;
  std::vector<PolicyParameter> parameters = {
      {"algorithm", T::kString, "LN_NELDERMEAD",
       "any NLopt algorithm by name (LN_*, GN_*, LD_* with finite differences)"},
      {"local", T::kString, "none", "an NLopt algorithm polishing the first one's result, or none"},
      {"objective", T::kString, "reward", "reward (maximise the predicted reward) or min-fuel"},
      {"pc", T::kNumber, "1e-4", "min-fuel: the predicted Pc to reach"},
      {"deviations", T::kString, "limit",
       "min-fuel: limit (keep every element deviation within its threshold) or ignore"},
      {"budget", T::kInteger, "1200", "objective evaluations per decision, shared by the candidate epochs"},
      {"max_dv", T::kNumber, "5", "bound on each delta-v component [m/s]"},
      {"starts", T::kInteger, "6", "starting points per epoch (the best of a coarse scan of the axes)"}};
  for (PolicyParameter& p : schedule_parameters()) parameters.push_back(std::move(p));
  return {"nlopt", "receding-horizon burn optimisation with NLopt on an STM prediction",
          std::move(parameters), [](const PolicyConfig& c) -> std::unique_ptr<Policy> {
            const nlopt::algorithm algorithm = algorithm_by_name(c.string("algorithm"), "algorithm");
            std::optional<nlopt::algorithm> local;
            if (c.string("local") != "none") local = algorithm_by_name(c.string("local"), "local");
            const std::string& objective = c.string("objective");
            if (objective != "reward" && objective != "min-fuel")
              throw std::invalid_argument(
                  "policy 'nlopt': parameter 'objective': expected reward or min-fuel, got " +
                  quoted_value(objective));
            const double pc = c.number("pc"), max_dv = c.number("max_dv");
            const long long budget = c.integer("budget");
            if (!(pc > 0.0 && pc < 1.0)) throw std::invalid_argument("policy 'nlopt': pc must be in (0, 1)");
            if (budget < 8 || budget > 1'000'000)
              throw std::invalid_argument("policy 'nlopt': budget must be in 8..1000000");
            if (!(max_dv > 0.0)) throw std::invalid_argument("policy 'nlopt': max_dv must be positive");
            const long long starts = c.integer("starts");
            if (starts < 1 || starts > 24)
              throw std::invalid_argument("policy 'nlopt': starts must be in 1..24");
            const std::string& deviations = c.string("deviations");
            if (deviations != "limit" && deviations != "ignore")
              throw std::invalid_argument(
                  "policy 'nlopt': parameter 'deviations': expected limit or ignore, got " +
                  quoted_value(deviations));
            return std::make_unique<NloptPlanner>(read_schedule(c), parse_info(c), algorithm, local,
                                                  objective == "min-fuel", pc, static_cast<int>(budget),
                                                  max_dv, static_cast<int>(starts), deviations == "limit");
          }};
}

}  // namespace cambench
