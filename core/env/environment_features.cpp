// The learning features of design §9: `obs=relative` (per debris slot, most dangerous first, what
// the prediction says of its encounter) or `obs=raw` (the paper's literal states).
#include <algorithm>
#include <cmath>

#include "cambench/astro/frames.h"
#include "cambench/env/environment.h"
#include "environment_impl.h"

namespace cambench {

int Environment::feature_count() const {
  const int k = impl_->options.feature_slots;
  return impl_->options.features == EnvironmentOptions::FeatureSet::kRelative ? 7 + 12 * k : 6 * (1 + k);
}

std::vector<PredictedConjunction> Environment::feature_predictions(const Observation& obs) const {
  const Impl& s = *impl_;
  const ConjunctionPredictor& exact = predictor();
  // Predictions in closed form are exact and cheap already.
  const bool closed_form = moves_in_closed_form(exact.force_model(), exact.propagator_options());
  if (s.options.feature_prediction == EnvironmentOptions::FeaturePrediction::kExact || closed_form ||
      obs.debris.size() + 1 != s.scenario.objects.size())
    return predict(obs);
  if (!s.linearized)
    s.linearized =
        std::make_unique<LinearizedConjunctionPredictor>(exact, static_cast<int>(obs.debris.size()));
  LinearizedConjunctionPredictor& fast = *s.linearized;
  if (!fast.can_anchor(obs.time_s)) return predict(obs);
  for (std::size_t k = 0; k <= obs.debris.size(); ++k) {
    const int object = static_cast<int>(k);
    const CartesianState& seen = k == 0 ? obs.protected_object.state : obs.debris[k - 1].state;
    if (fast.covers(object, obs.time_s, seen)) continue;
    try {
      fast.anchor(object, obs.time_s, seen);
    } catch (const PropagationError&) {
      return predict(obs);  // the integration says why, the same way
    }
  }
  return fast.predict(obs.time_s, obs.protected_object, obs.debris, obs.hbr_m);
}

int Environment::feature_anchors() const { return impl_->linearized ? impl_->linearized->anchors_made() : 0; }

std::vector<double> Environment::features(const Observation& obs) const {
  const EnvironmentOptions& o = impl_->options;
  const auto slots = static_cast<std::size_t>(o.feature_slots);
  const auto clip = [](double v, double limit) { return std::clamp(v, -limit, limit); };
  std::vector<double> f;
  f.reserve(static_cast<std::size_t>(feature_count()));
  if (o.features == EnvironmentOptions::FeatureSet::kRaw) {
    // The paper's literal observation: positions over 10,000 km, velocities over 10 km/s.
    const auto push_state = [&](const CartesianState& x) {
      for (int i = 0; i < 3; ++i) f.push_back(x.position_m[i] / 1e7);
      for (int i = 0; i < 3; ++i) f.push_back(x.velocity_mps[i] / 1e4);
    };
    push_state(obs.protected_object.state);
    for (std::size_t k = 0; k < slots; ++k) {
      if (k < obs.debris.size())
        push_state(obs.debris[k].state);
      else
        f.insert(f.end(), 6, 0.0);
    }
    return f;
  }
  f.push_back(obs.fuel_budget_mps > 0.0 ? obs.fuel_left_mps / obs.fuel_budget_mps : 0.0);
  f.push_back(obs.time_s / obs.end_s);
  for (int c = static_cast<int>(RewardComponent::kA); c <= static_cast<int>(RewardComponent::kArgp); ++c) {
    f.push_back(
        clip(obs.known_values[static_cast<std::size_t>(c)] / o.thresholds.values[static_cast<std::size_t>(c)],
             o.deviation_clip));
  }
  std::vector<PredictedConjunction> ahead = obs.predictions.size() == obs.debris.size() && !obs.debris.empty()
                                                ? obs.predictions
                                                : feature_predictions(obs);
  // Most dangerous first: higher Pc, then smaller miss, then debris order.
  std::stable_sort(ahead.begin(), ahead.end(),
                   [](const PredictedConjunction& a, const PredictedConjunction& b) {
                     if (a.found != b.found) return a.found;
                     if (a.pc != b.pc) return a.pc > b.pc;
                     return a.miss_m < b.miss_m;
                   });
  for (std::size_t k = 0; k < slots; ++k) {
    if (k >= ahead.size() || !ahead[k].found) {
      f.insert(f.end(), 12, 0.0);
      continue;
    }
    const PredictedConjunction& p = ahead[k];
    const ObservedObject& d = obs.debris[static_cast<std::size_t>(p.debris)];
    f.push_back(1.0);
    f.push_back(clip((p.tca_s - obs.time_s) / obs.end_s, 1.0));
    for (int i = 0; i < 3; ++i) f.push_back(clip(p.miss_rtn_m[i] / 1e3, 10.0));
    for (int i = 0; i < 3; ++i) f.push_back(p.relative_velocity_rtn_mps[i] / 1e4);
    f.push_back(std::log10(std::max(p.pc, 1e-30)) / 10.0);
    const Mat3 rtn = rtn_basis(d.state.position_m, d.state.velocity_mps);
    const Mat3 cov_rtn = rtn.transpose() * d.covariance.topLeftCorner<3, 3>() * rtn;
    for (int i = 0; i < 3; ++i) f.push_back(std::sqrt(std::max(cov_rtn(i, i), 0.0)) / 1e3);
  }
  return f;
}

}  // namespace cambench
