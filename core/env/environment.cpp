// The episode (design §9): reset, step with burns and waits, the end of the window, the outcome.
// The observation model, the scoring and the features have files of their own.
#include "cambench/env/environment.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "cambench/astro/constants.h"
#include "cambench/astro/frames.h"
#include "cambench/astro/sgp4.h"
#include "environment_impl.h"

namespace cambench {

namespace {

Action make_action(double dv_r, double dv_t, double dv_n, double wait_days) {
  Action a;
  a.dv_mps = Vec3(dv_r, dv_t, dv_n);
  a.wait_s = wait_days * 86400.0;
  return a;
}

}  // namespace

Action discrete_action(int index) {
  if (index < 0 || index >= kDiscreteActionCount)
    throw std::out_of_range("discrete action " + std::to_string(index) + " is not in [0, 625)");
  const auto v = [](int i) { return kDiscreteActionValues[static_cast<std::size_t>(i)]; };
  return make_action(v(index / 125), v(index / 25 % 5), v(index / 5 % 5), v(index % 5));
}

ForceModel scenario_force_model(const Scenario& scenario) {
  Constants constants = constants_by_name(scenario.constants);
  constants.mu_m3ps2 = scenario.mu_m3ps2;
  return ForceModel::parse(scenario.force_model, constants);
}

PropagatorOptions Environment::Impl::propagator_options(double rtol) const {
  PropagatorOptions p = PropagatorOptions::for_rtol(rtol);
  p.detect_surface_impact = scenario.surface_impacts;
  p.method = options.two_body;
  return p;
}

Environment::Environment(EnvironmentOptions options) : impl_(std::make_unique<Impl>()) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("environment: " + why);
  impl_->options = std::move(options);
  impl_->shaped = ShapedReward(impl_->options.thresholds);
}

Environment::~Environment() = default;
Environment::Environment(Environment&&) noexcept = default;
Environment& Environment::operator=(Environment&&) noexcept = default;

void Environment::reset(const Scenario& scenario, std::uint64_t episode_seed) {
  Impl& s = *impl_;
  validate(scenario);
  s.scenario = scenario;
  s.seed = episode_seed;
  s.end_s = scenario.duration_s;
  s.fuel_left_mps = scenario.objects[0].fuel_mps;
  s.values = {};
  s.shaped = ShapedReward(s.options.thresholds);
  s.outcome = {};
  s.outcome.min_miss_m = std::numeric_limits<double>::quiet_NaN();
  s.reference.reset();
  s.linearized.reset();
  const ForceModel model = scenario_force_model(scenario);
  s.predictor = std::make_unique<ConjunctionPredictor>(model, s.propagator_options(s.options.prediction_rtol),
                                                       s.options.pc, s.end_s, s.options.end_margin_s,
                                                       s.options.screening_distance_m);
  const std::size_t n_debris = scenario.objects.size() - 1;
  s.hbr_m.resize(n_debris);
  for (std::size_t k = 0; k < n_debris; ++k) {
    s.hbr_m[k] =
        scenario.hbr_m ? *scenario.hbr_m : scenario.objects[0].radius_m + scenario.objects[k + 1].radius_m;
  }
  s.find_nominal_tcas();
  s.draw_biases();
  std::vector<CartesianState> states;
  for (const ScenarioObject& o : scenario.objects) states.push_back(o.state);
  if (scenario.debris_motion == "sgp4") {
    // The paper's dynamics: the protected object integrated, every debris where SGP4 puts it at each
    // time the integration asks for (TEME of date, read as the scenario's inertial frame).
    PropagatorOptions options = s.propagator_options(s.options.rtol);
    options.method = PropagatorOptions::Method::kNumerical;
    s.truth = std::make_unique<Propagator>(model, 0.0, std::vector<CartesianState>{states[0]}, options);
    for (std::size_t k = 1; k < scenario.objects.size(); ++k) {
      const auto& [line1, line2] = scenario.source.element_sets[k];
      const Sgp4 sgp4(parse_tle(line1, line2));
      const double epoch_mjd2000 = scenario.epoch_mjd2000;
      s.truth->add_ephemeris_object(
          [sgp4, epoch_mjd2000](double t_s) { return sgp4.state_at_mjd2000(epoch_mjd2000 + t_s / 86400.0); });
    }
  } else {
    s.truth =
        std::make_unique<Propagator>(model, 0.0, std::move(states), s.propagator_options(s.options.rtol));
  }
  s.truth->watch_closest_approaches(0);
  s.done = false;
  s.started = true;
  if (s.options.first_decision_lead_s) {
    // Coast to the first decision; what passes before it is scored and enters the first step's reward.
    double first_tca_s = std::numeric_limits<double>::infinity();
    for (double t : s.nominal_tca_s) {
      if (std::isfinite(t)) first_tca_s = std::min(first_tca_s, t);
    }
    const double latest_s = std::max(0.0, s.end_s - s.options.base_step_s);
    const double t1 = std::isfinite(first_tca_s)
                          ? std::clamp(first_tca_s - *s.options.first_decision_lead_s, 0.0, latest_s)
                          : 0.0;
    if (t1 > 0.0) s.score(s.truth->propagate_to(t1, Propagator::Landing::kInterpolated));
  }
  s.observe(0);
}

const Observation& Environment::observation() const { return impl_->observation; }
bool Environment::done() const { return impl_->done; }

void Environment::check_action(const Action& action) {
  if (!action.dv_mps.allFinite() || !std::isfinite(action.wait_s))
    throw std::invalid_argument("action is not finite");
  // A positive wait shorter than this would let a policy make decisions without end.
  if (action.wait_s > 0.0 && action.wait_s < kMinWaitS)
    throw std::invalid_argument(
        "action: a wait of " + std::to_string(action.wait_s) +
        " s; a positive wait is at least 1 s (0: one base step, < 0: no further decision)");
}

StepResult Environment::step(const Action& action) {
  Impl& s = *impl_;
  if (s.done) throw std::logic_error("step() after the episode ended (call reset)");
  check_action(action);
  StepResult result;
  const double t = s.truth->time_s();
  const double dv = action.dv_mps.norm();
  if (dv > 0.0) {
    // A tiny tolerance so that spending exactly the budget in several burns is not refused by rounding.
    if (dv > s.fuel_left_mps + 1e-12) {
      result.infeasible = true;
      ++s.outcome.infeasible_actions;
    } else {
      const CartesianState& p = s.truth->state(0);
      if (!s.reference) {
        s.reference = std::make_unique<Propagator>(s.truth->force_model(), t, std::vector<CartesianState>{p},
                                                   s.propagator_options(s.options.rtol));
      }
      const Vec3 dv_inertial = s.options.dv_frame == EnvironmentOptions::DvFrame::kRtn
                                   ? rtn_to_inertial(action.dv_mps, p)
                                   : action.dv_mps;
      s.truth->apply_burn(0, dv_inertial);
      s.fuel_left_mps = std::max(0.0, s.fuel_left_mps - dv);
      s.values[static_cast<std::size_t>(RewardComponent::kFuel)] += dv;
      ++s.outcome.n_burns;
      result.burned = true;
    }
  }
  ++s.outcome.n_decisions;
  const bool last_decision = s.options.max_decisions > 0 && s.outcome.n_decisions >= s.options.max_decisions;
  const double next = action.wait_s < 0.0 || last_decision
                          ? s.end_s
                          : t + (action.wait_s == 0.0 ? s.options.base_step_s : action.wait_s);
  // Waits that add up to the window (10 x 86.4 s) may miss its end by rounding: that is the end.
  if (next < s.end_s - 1e-9 * s.end_s) {
    s.score(s.truth->propagate_to(next, Propagator::Landing::kInterpolated));
    s.update_deviations(Propagator::Landing::kInterpolated);
  } else {
    s.score(s.truth->propagate_to(s.end_s, Propagator::Landing::kExact));
    s.update_deviations(Propagator::Landing::kExact);
    // Encounters just past the window's end still count (design §5); the deviations are the window's.
    if (s.options.end_margin_s > 0.0)
      s.score(s.truth->propagate_to(s.end_s + s.options.end_margin_s, Propagator::Landing::kInterpolated));
    s.done = true;
  }
  result.reward = s.shaped.step(s.values) - (result.burned ? s.options.burn_cost : 0.0);
  s.outcome.shaped_return += result.reward;
  result.done = s.done;
  if (s.done) {
    s.outcome.values = s.values;
    s.outcome.pc_total = s.values[static_cast<std::size_t>(RewardComponent::kPc)];
    s.outcome.dv_mps = s.values[static_cast<std::size_t>(RewardComponent::kFuel)];
    s.outcome.reward = evaluate_reward(s.values, s.options.thresholds);
    s.outcome.reward.total -= s.options.burn_cost * s.outcome.n_burns;
  }
  s.observe(s.outcome.n_decisions);  // at the end too: what a learner bootstrapping there would see
  return result;
}

const EpisodeOutcome& Environment::outcome() const {
  if (!impl_->started || !impl_->done) throw std::logic_error("the episode has not ended");
  return impl_->outcome;
}

std::vector<CartesianState> Environment::truth() const {
  if (!impl_->truth) throw std::logic_error("no episode (call reset)");
  return impl_->truth->states();
}

const EnvironmentOptions& Environment::options() const { return impl_->options; }
const ConjunctionPredictor& Environment::predictor() const {
  if (!impl_->predictor) throw std::logic_error("no episode (call reset)");
  return *impl_->predictor;
}
const Scenario& Environment::scenario() const { return impl_->scenario; }

std::vector<PredictedConjunction> Environment::predict(const Observation& obs) const {
  return predictor().predict(obs.time_s, obs.protected_object, obs.debris, obs.hbr_m);
}

}  // namespace cambench
