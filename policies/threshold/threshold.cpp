// threshold: the operational baseline. When the predicted Pc of a conjunction ahead exceeds `pc` and
// its TCA is within `lead_hours`, burn `dv` along `direction` now; the next decisions re-check with the
// burned orbit, up to `max_burns` burns.
#include <cmath>
#include <stdexcept>

#include "builtin_entries.h"
#include "cambench/astro/frames.h"
#include "planning.h"

namespace cambench {

namespace {

class ThresholdPolicy final : public Policy {
 public:
  ThresholdPolicy(double pc, double dv, const Vec3& direction, double lead_s, int max_burns, double wait_s,
                  bool truth)
      : pc_(pc),
        dv_(dv),
        direction_(direction),
        lead_s_(lead_s),
        max_burns_(max_burns),
        wait_s_(wait_s),
        truth_(truth) {}
  ObservationNeeds needs() const override { return {true, false, truth_}; }
  void reset(const EpisodeInfo& info) override {
    inertial_ = info.environment->dv_frame == EnvironmentOptions::DvFrame::kInertial;
    burns_ = 0;
  }
  Action act(const Observation& obs) override {
    Action a;
    a.wait_s = wait_s_;
    if (burns_ >= max_burns_ || obs.fuel_left_mps < dv_) return a;
    bool risky = false;
    for (const PredictedConjunction& c : obs.predictions) {
      risky = risky || (c.found && c.pc > pc_ && c.tca_s > obs.time_s && c.tca_s - obs.time_s <= lead_s_);
    }
    if (!risky) return a;
    const CartesianState& x = obs.protected_object.state;
    a.dv_mps = dv_ * (inertial_ ? Vec3(rtn_to_inertial(direction_, x)) : direction_);
    ++burns_;
    return a;
  }

 private:
  double pc_, dv_;
  Vec3 direction_;
  double lead_s_;
  int max_burns_;
  double wait_s_;
  bool truth_;
  bool inertial_ = false;
  int burns_ = 0;
};

}  // namespace

PolicyInfo threshold_policy_info() {
  using T = PolicyParameter::Type;
  return {"threshold",
          "burns a fixed delta-v when a predicted Pc exceeds a threshold (the operational baseline)",
          {{"pc", T::kNumber, "1e-4", "trigger: predicted Pc of one conjunction"},
           {"dv", T::kNumber, "0.1", "delta-v of a burn [m/s]"},
           {"direction", T::kString, "T", kDirectionDoc},
           {"lead_hours", T::kNumber, "12", "burn only when the risky TCA is at most this far ahead"},
           {"max_burns", T::kInteger, "2", "burns per episode at most"},
           {"wait_days", T::kNumber, "0.02", "time between decisions"},
           {"info", T::kString, "observation", kInfoDoc}},
          [](const PolicyConfig& c) -> std::unique_ptr<Policy> {
            const double pc = c.number("pc"), dv = c.number("dv"), lead = c.number("lead_hours") * 3600.0;
            const double wait = c.number("wait_days") * 86400.0;
            const long long max_burns = c.integer("max_burns");
            if (!(pc >= 0.0 && pc <= 1.0))
              throw std::invalid_argument("policy 'threshold': pc must be in [0, 1]");
            if (!(dv > 0.0)) throw std::invalid_argument("policy 'threshold': dv must be positive");
            if (!(lead > 0.0)) throw std::invalid_argument("policy 'threshold': lead_hours must be positive");
            if (!(wait >= kMinWaitS))
              throw std::invalid_argument("policy 'threshold': wait_days must be at least 1 s (1.2e-5 days)");
            if (max_burns < 0 || max_burns > 1000)
              throw std::invalid_argument("policy 'threshold': max_burns must be in 0..1000");
            return std::make_unique<ThresholdPolicy>(pc, dv,
                                                     direction_rtn(c.string("direction"), "threshold"), lead,
                                                     static_cast<int>(max_burns), wait, parse_info(c));
          }};
}

}  // namespace cambench
