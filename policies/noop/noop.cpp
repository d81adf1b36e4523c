// noop: never maneuvers. The reference point of every comparison: its outcome is the scenario's own
// risk.
#include <stdexcept>

#include "builtin_entries.h"

namespace cambench {

namespace {

class NoopPolicy final : public Policy {
 public:
  explicit NoopPolicy(double wait_s) : wait_s_(wait_s) {}
  void reset(const EpisodeInfo&) override {}
  Action act(const Observation&) override {
    Action a;
    a.wait_s = wait_s_;
    return a;
  }

 private:
  double wait_s_;
};

}  // namespace

PolicyInfo noop_policy_info() {
  return {"noop",
          "never maneuvers (the reference point)",
          {{"wait_days", PolicyParameter::Type::kNumber, "0.01",
            "time between decisions (0: one base step; < 0: a single decision)"}},
          [](const PolicyConfig& c) -> std::unique_ptr<Policy> {
            const double wait = c.number("wait_days") * 86400.0;
            if (wait > 0.0 && wait < kMinWaitS)
              throw std::invalid_argument("policy 'noop': wait_days must be 0, negative or at least 1 s");
            return std::make_unique<NoopPolicy>(wait);
          }};
}

}  // namespace cambench
