// cem: cross-entropy search over the burn epoch and the delta-v (Space Navigator's best method), on
// the same STM prediction and receding-horizon loop as nlopt: sample plans from a Gaussian, keep the
// elites, refit, repeat.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "builtin_entries.h"
#include "cambench/base/random.h"
#include "cambench/env/seed_purposes.h"
#include "planning.h"

namespace cambench {

namespace {

class CemPlanner final : public RecedingHorizonPlanner {
 public:
  CemPlanner(PlannerSchedule schedule, bool truth, int samples, int elites, int iterations, double sigma,
             double max_dv)
      : RecedingHorizonPlanner(schedule, truth),
        samples_(samples),
        elites_(elites),
        iterations_(iterations),
        sigma_(sigma),
        max_dv_(max_dv) {}

 protected:
  Plan optimise(const BurnEvaluator& e, const Observation& obs) override {
    Random rng(derive_seed(info().seed, static_cast<std::uint64_t>(decision()), seed_purpose::kCemSamples));
    const int epochs = e.burn_time_count();
    // The search distribution: epoch index (continuous, rounded) and delta-v, independent Gaussians.
    Eigen::Vector4d mean(0.0, 0.0, 0.0, 0.0), sd(0.5 * (epochs - 1), sigma_, sigma_, sigma_);
    Plan best;
    struct Sample {
      Eigen::Vector4d x;
      double reward;
    };
    std::vector<Sample> population(static_cast<std::size_t>(samples_));
    for (int it = 0; it < iterations_; ++it) {
      for (Sample& s : population) {
        for (int i = 0; i < 4; ++i) s.x[i] = mean[i] + sd[i] * rng.normal();
        s.x[0] = std::clamp(std::round(s.x[0]), 0.0, static_cast<double>(epochs - 1));
        Vec3 dv = s.x.tail<3>().cwiseMax(-max_dv_).cwiseMin(max_dv_);
        if (dv.norm() > obs.fuel_left_mps) dv *= obs.fuel_left_mps / dv.norm();
        s.x.tail<3>() = dv;
        s.reward = score(e, static_cast<int>(s.x[0]), dv);
        if (s.reward > best.predicted_reward) best = {static_cast<int>(s.x[0]), dv, s.reward};
      }
      // Elites by index (ties by sample order): sorting the samples themselves would go through
      // std::stable_sort's temporary buffer, which GCC 12 does not align for Eigen's 32-byte vectors.
      std::vector<int> order(population.size());
      std::iota(order.begin(), order.end(), 0);
      std::sort(order.begin(), order.end(), [&](int a, int b) {
        const double ra = population[static_cast<std::size_t>(a)].reward,
                     rb = population[static_cast<std::size_t>(b)].reward;
        return ra != rb ? ra > rb : a < b;
      });
      const auto elite = [&](int k) -> const Eigen::Vector4d& {
        return population[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])].x;
      };
      Eigen::Vector4d m = Eigen::Vector4d::Zero(), v = Eigen::Vector4d::Zero();
      for (int k = 0; k < elites_; ++k) m += elite(k);
      m /= elites_;
      for (int k = 0; k < elites_; ++k) v += (elite(k) - m).cwiseAbs2();
      mean = m;
      // A floor keeps the search alive (1 mm/s, a tenth of an epoch).
      sd = (v / elites_).cwiseSqrt().cwiseMax(Eigen::Vector4d(0.1, 1e-3, 1e-3, 1e-3));
    }
    return best;
  }

 private:
  int samples_, elites_, iterations_;
  double sigma_, max_dv_;
};

}  // namespace

PolicyInfo cem_policy_info() {
  using T = PolicyParameter::Type;
  std::vector<PolicyParameter> parameters = {
      {"samples", T::kInteger, "64", "plans sampled per iteration"},
      {"elites", T::kInteger, "8", "best plans the distribution is refitted to"},
      {"iterations", T::kInteger, "5", "iterations per decision"},
      {"sigma", T::kNumber, "0.5", "initial standard deviation of each delta-v component [m/s]"},
      {"max_dv", T::kNumber, "5", "bound on each delta-v component [m/s]"}};
  for (PolicyParameter& p : schedule_parameters()) parameters.push_back(std::move(p));
  return {"cem", "cross-entropy search over burn epoch and delta-v on an STM prediction",
          std::move(parameters), [](const PolicyConfig& c) -> std::unique_ptr<Policy> {
            const long long samples = c.integer("samples"), elites = c.integer("elites"),
                            iterations = c.integer("iterations");
            const double sigma = c.number("sigma"), max_dv = c.number("max_dv");
            if (samples < 2 || samples > 100000)
              throw std::invalid_argument("policy 'cem': samples must be in 2..100000");
            if (elites < 1 || elites > samples)
              throw std::invalid_argument("policy 'cem': elites must be in 1..samples");
            if (iterations < 1 || iterations > 1000)
              throw std::invalid_argument("policy 'cem': iterations must be in 1..1000");
            if (!(sigma > 0.0)) throw std::invalid_argument("policy 'cem': sigma must be positive");
            if (!(max_dv > 0.0)) throw std::invalid_argument("policy 'cem': max_dv must be positive");
            return std::make_unique<CemPlanner>(read_schedule(c), parse_info(c), static_cast<int>(samples),
                                                static_cast<int>(elites), static_cast<int>(iterations), sigma,
                                                max_dv);
          }};
}

}  // namespace cambench
