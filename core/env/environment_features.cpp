// The learning features of design §9: `obs=relative` (per debris slot, most dangerous first, what
// the prediction says of its encounter) or `obs=raw` (the paper's literal states).
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "cambench/astro/frames.h"
#include "cambench/env/environment.h"
#include "environment_impl.h"

namespace cambench {

int Environment::feature_count() const {
  const int k = impl_->options.feature_slots;
  return impl_->options.features == EnvironmentOptions::FeatureSet::kRelative ? 7 + 12 * k : 6 * (1 + k);
}

namespace {

// Clips that only bind for states no bound Earth orbit has, so that every feature has a finite range:
// 100,000 km and 100 km/s in the raw states' and relative velocity's units, 10,000 km of sigma.
constexpr double kStateClip = 10.0;
constexpr double kVelocityClip = 10.0;
constexpr double kSigmaClipKm = 1e4;

}  // namespace

std::vector<PredictedConjunction> most_dangerous_first(std::vector<PredictedConjunction> predictions) {
  std::stable_sort(predictions.begin(), predictions.end(),
                   [](const PredictedConjunction& a, const PredictedConjunction& b) {
                     if (a.found != b.found) return a.found;
                     if (a.pc != b.pc) return a.pc > b.pc;
                     return a.miss_m < b.miss_m;
                   });
  return predictions;
}

Environment::FeatureBounds Environment::feature_bounds(double shortest_window_s) const {
  if (!(shortest_window_s > 0.0))
    throw std::invalid_argument("feature_bounds: the shortest window must be positive");
  const EnvironmentOptions& o = impl_->options;
  FeatureBounds b;
  const auto add = [&b](int count, double low, double high) {
    b.low.insert(b.low.end(), static_cast<std::size_t>(count), low);
    b.high.insert(b.high.end(), static_cast<std::size_t>(count), high);
  };
  if (o.features == EnvironmentOptions::FeatureSet::kRaw) {
    add(feature_count(), -kStateClip, kStateClip);
    return b;
  }
  add(1, 0.0, 1.0);  // fuel left / budget
  // The elapsed fraction, with room for the rounding of (window + margin) / window.
  add(1, 0.0, (1.0 + o.end_margin_s / shortest_window_s) * (1.0 + 1e-12));
  add(5, -o.deviation_clip, o.deviation_clip);
  for (int k = 0; k < o.feature_slots; ++k) {
    add(1, 0.0, 1.0);                       // present
    add(1, -1.0, 1.0);                      // time to TCA / window
    add(3, -10.0, 10.0);                    // miss, km
    add(3, -kVelocityClip, kVelocityClip);  // relative velocity / 10 km/s
    add(1, -3.0, 0.0);                      // log10 Pc / 10
    add(3, 0.0, kSigmaClipKm);              // sigmas, km
  }
  return b;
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
      for (int i = 0; i < 3; ++i) f.push_back(clip(x.position_m[i] / 1e7, kStateClip));
      for (int i = 0; i < 3; ++i) f.push_back(clip(x.velocity_mps[i] / 1e4, kStateClip));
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
  const std::vector<PredictedConjunction> ahead = most_dangerous_first(
      obs.predictions.size() == obs.debris.size() && !obs.debris.empty() ? obs.predictions
                                                                         : feature_predictions(obs));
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
    for (int i = 0; i < 3; ++i) f.push_back(clip(p.relative_velocity_rtn_mps[i] / 1e4, kVelocityClip));
    f.push_back(std::log10(std::max(p.pc, 1e-30)) / 10.0);
    const Mat3 rtn = rtn_basis(d.state.position_m, d.state.velocity_mps);
    const Mat3 cov_rtn = rtn.transpose() * d.covariance.topLeftCorner<3, 3>() * rtn;
    for (int i = 0; i < 3; ++i)
      f.push_back(std::min(std::sqrt(std::max(cov_rtn(i, i), 0.0)) / 1e3, kSigmaClipKm));
  }
  return f;
}

}  // namespace cambench
