// What the truth's closest approaches score (design §8-9): the nominal TCAs the observation model
// needs, each approach's Pc with the covariance reported at TCA, the running total, and the element
// deviations from the unmaneuvered orbit.
#include <cmath>
#include <limits>
#include <stdexcept>

#include "cambench/astro/frames.h"
#include "cambench/base/format.h"
#include "environment_impl.h"

namespace cambench {

void Environment::Impl::find_nominal_tcas() {
  const int n_debris = static_cast<int>(scenario.objects.size()) - 1;
  nominal_tca_s.assign(static_cast<std::size_t>(n_debris), std::numeric_limits<double>::quiet_NaN());
  bool all_known = true;
  for (int k = 0; k < n_debris; ++k) {
    const auto& hint = scenario.objects[static_cast<std::size_t>(k) + 1].nominal_tca_s;
    if (hint)
      nominal_tca_s[static_cast<std::size_t>(k)] = *hint;
    else
      all_known = false;
  }
  if (all_known) return;
  // A bank without hints: the closest of each debris' approaches over the window, found once.
  std::vector<CartesianState> states;
  for (const ScenarioObject& o : scenario.objects) states.push_back(o.state);
  Propagator look_ahead(scenario_force_model(scenario), 0.0, states,
                        propagator_options(options.prediction_rtol));
  look_ahead.watch_closest_approaches(0);
  std::vector<double> best(static_cast<std::size_t>(n_debris), std::numeric_limits<double>::infinity());
  for (const ClosestApproach& ca : look_ahead.propagate_to(end_s + options.end_margin_s)) {
    const auto k = static_cast<std::size_t>(ca.object - 1);
    if (scenario.objects[k + 1].nominal_tca_s || ca.miss_m >= best[k]) continue;
    best[k] = ca.miss_m;
    nominal_tca_s[k] = ca.tca_s;
  }
  for (double& t : nominal_tca_s) {
    if (std::isnan(t)) t = end_s;
  }
}

// Scores the truth's closest approaches and keeps the running total.
void Environment::Impl::score(const std::vector<ClosestApproach>& approaches) {
  for (const ClosestApproach& ca : approaches) {
    const auto k = static_cast<std::size_t>(ca.object - 1);
    if (std::isnan(outcome.min_miss_m) || ca.miss_m < outcome.min_miss_m) outcome.min_miss_m = ca.miss_m;
    if (ca.miss_m < hbr_m[k]) outcome.collision = true;
    const EnvironmentOptions::TcaCovariances reported = options.covariances_at_tca(ca.primary, ca.secondary);
    const Mat3& cov_debris = reported.debris_m2;
    const Mat3& cov_protected = reported.protected_m2;
    ScoredConjunction scored{
        static_cast<int>(k),        ca.tca_s, ca.miss_m, 0.0, PcStatus::kOk, ca.primary, ca.secondary,
        cov_protected + cov_debris, hbr_m[k]};
    if (ca.miss_m < options.screening_distance_m) {
      const PcResult r =
          options.pc.evaluate(ca.primary, cov_protected, scenario.objects[0].radius_m, ca.secondary,
                              cov_debris, scenario.objects[k + 1].radius_m, hbr_m[k]);
      if (!std::isfinite(r.pc))
        throw std::runtime_error("Pc of the conjunction with debris " + std::to_string(k) +
                                 " at t = " + format_double(ca.tca_s) + " s: " + r.message);
      scored.pc = r.pc;
      scored.status = r.status;
      outcome.conjunctions.push_back(scored);
    }
    outcome.closest_approaches.push_back(std::move(scored));
  }
  std::vector<double> p;
  for (const ScoredConjunction& c : outcome.conjunctions) p.push_back(c.pc);
  values[static_cast<std::size_t>(RewardComponent::kPc)] = combine_probabilities(p);
}

// Deviations of the protected orbit from its unmaneuvered reference at the truth's epoch.
void Environment::Impl::update_deviations(Propagator::Landing landing) {
  if (!reference) return;  // never burned: no deviation
  reference->propagate_to(truth->time_s(), landing);
  set_element_deviations(state_to_elements(truth->state(0), scenario.mu_m3ps2),
                         state_to_elements(reference->state(0), scenario.mu_m3ps2), &values);
}

}  // namespace cambench
