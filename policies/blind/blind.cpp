// blind: a control for learned policies. One fixed burn (`dv` along `direction` of the protected
// object's RTN frame) at a fixed time (`at_hours` after the start, or at the start), whatever it
// observes, then a coast to the end: what "avoids collisions" means when burning blindly does too.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "builtin_entries.h"
#include "cambench/astro/frames.h"
#include "planning.h"

namespace cambench {

namespace {

class BlindPolicy final : public Policy {
 public:
  BlindPolicy(double dv_mps, const Vec3& direction, double at_s)
      : dv_mps_(dv_mps), direction_(direction), at_s_(at_s) {}
  void reset(const EpisodeInfo& info) override {
    inertial_ = info.environment && info.environment->dv_frame == EnvironmentOptions::DvFrame::kInertial;
  }
  Action act(const Observation& obs) override {
    Action a;
    // Wait for the burn's time (the window may end first); within the shortest wait of it, burn now.
    if (at_s_ - obs.time_s >= kMinWaitS) {
      a.wait_s = at_s_ - obs.time_s;
      return a;
    }
    const double dv = std::min(dv_mps_, obs.fuel_left_mps);  // never more than the fuel left
    const Vec3 rtn = dv * direction_;
    a.dv_mps = inertial_ ? Vec3(rtn_to_inertial(rtn, obs.protected_object.state)) : rtn;
    a.wait_s = -1.0;  // then coast to the end
    return a;
  }

 private:
  double dv_mps_;
  Vec3 direction_;
  double at_s_;
  bool inertial_ = false;
};

}  // namespace

PolicyInfo blind_policy_info() {
  using T = PolicyParameter::Type;
  return {"blind",
          "one fixed burn at a fixed time whatever it observes, then a coast (a control for learned "
          "policies)",
          {{"dv", T::kNumber, "1", "delta-v of the burn [m/s] (at most the fuel left)"},
           {"direction", T::kString, "T", kDirectionDoc},
           {"at_hours", T::kNumber, "0", "when to burn, after the start of the window"}},
          [](const PolicyConfig& c) -> std::unique_ptr<Policy> {
            const double dv = c.number("dv"), at_hours = c.number("at_hours");
            if (!(dv > 0.0 && dv <= 1000.0))
              throw std::invalid_argument("policy 'blind': dv must be in (0, 1000]");
            if (!(at_hours >= 0.0 && at_hours <= 1e5))
              throw std::invalid_argument("policy 'blind': at_hours must be in [0, 100000]");
            return std::make_unique<BlindPolicy>(dv, direction_rtn(c.string("direction"), "blind"),
                                                 at_hours * 3600.0);
          }};
}

}  // namespace cambench
