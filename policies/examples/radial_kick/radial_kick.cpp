// An example policy plug-in: `radial-kick` burns once, along the radial direction, when the Pc
// predicted for an encounter ahead exceeds `pc`. A radial burn moves the protected object within the
// encounter plane while barely changing its semi-major axis.
#include <memory>

#include "cambench/astro/frames.h"
#include "cambench/policies/plugin.h"

namespace {

class RadialKick final : public cambench::Policy {
 public:
  RadialKick(double pc, double dv_mps) : pc_(pc), dv_mps_(dv_mps) {}

  // Ask the host for the encounters predicted from each observation.
  cambench::ObservationNeeds needs() const override { return {.predictions = true}; }

  void reset(const cambench::EpisodeInfo& info) override {
    inertial_ = info.environment->dv_frame == cambench::EnvironmentOptions::DvFrame::kInertial;
    burned_ = false;
  }

  cambench::Action act(const cambench::Observation& observation) override {
    cambench::Action action;
    action.wait_s = 0.02 * 86400.0;  // decide again in 0.02 days
    if (burned_ || observation.fuel_left_mps < dv_mps_) return action;
    for (const cambench::PredictedConjunction& c : observation.predictions) {
      if (c.found && c.tca_s > observation.time_s && c.pc > pc_) {
        const cambench::Vec3 radial(dv_mps_, 0.0, 0.0);  // in the protected object's RTN frame
        action.dv_mps =
            inertial_ ? cambench::rtn_to_inertial(radial, observation.protected_object.state) : radial;
        burned_ = true;
        break;
      }
    }
    return action;
  }

 private:
  double pc_, dv_mps_;
  bool inertial_ = false, burned_ = false;
};

void register_policies(cambench::PolicyRegistry& registry) {
  registry.add({"radial-kick",
                "example plug-in: one radial burn when a predicted Pc exceeds pc",
                {{"pc", cambench::PolicyParameter::Type::kNumber, "1e-4", "trigger: predicted Pc"},
                 {"dv", cambench::PolicyParameter::Type::kNumber, "0.5", "size of the burn [m/s]"}},
                [](const cambench::PolicyConfig& config) -> std::unique_ptr<cambench::Policy> {
                  return std::make_unique<RadialKick>(config.number("pc"), config.number("dv"));
                }});
}

}  // namespace

CAMBENCH_PLUGIN("radial-kick-example", register_policies)
