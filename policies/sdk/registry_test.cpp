#include "cambench/policies/registry.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "cambench/drqn/drqn.h"
#include "cambench/policies/builtins.h"

namespace cambench {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(PolicyRegistryTest, UnknownNamesAndParametersListTheValidOnes) {
  const PolicyRegistry& r = global_policy_registry();
  EXPECT_EQ(
      error_of([&] { r.make("nothing"); }),
      "unknown policy 'nothing' (valid: blind, cem, drqn, nlopt, noop, operational, random, threshold)");
  EXPECT_EQ(error_of([&] { r.make("noop(wait=1)"); }),
            "policy 'noop': unknown parameter 'wait' (valid: wait_days)");
  EXPECT_NE(error_of([&] { r.make("noop(wait_days=soon)"); }).find("wait_days"), std::string::npos);
  EXPECT_NE(error_of([&] { r.make("noop(wait_days"); }), "");
}

TEST(PolicyRegistryTest, PolicyParameterValuesAreChecked) {
  const PolicyRegistry& r = global_policy_registry();
  const std::string unknown = error_of([&] { r.make("nlopt(algorithm=LN_FASTEST)"); });
  EXPECT_NE(unknown.find("unknown algorithm 'LN_FASTEST' (valid: GN_DIRECT,"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("LN_COBYLA"), std::string::npos);
  EXPECT_NE(error_of([&] { r.make("nlopt(objective=cheap)"); }).find("expected reward or min-fuel"),
            std::string::npos);
  EXPECT_NE(error_of([&] { r.make("threshold(direction=up)"); }).find("expected R, T, N"), std::string::npos);
  EXPECT_NE(error_of([&] { r.make("cem(info=oracle)"); }).find("expected observation or truth"),
            std::string::npos);
  EXPECT_NE(error_of([&] { r.make("cem(elites=100)"); }).find("elites"), std::string::npos);
  EXPECT_NO_THROW(r.make("threshold(direction=-N,pc=1e-5)"));
  // The planners' belief options, and the operational rule's.
  for (const char* planner : {"nlopt", "cem"}) {
    const std::string p = planner;
    EXPECT_NE(error_of([&] { r.make(p + "(belief=exact)"); }).find("expected covariance or point"),
              std::string::npos);
    EXPECT_NE(error_of([&] { r.make(p + "(restore=maybe)"); }).find("expected on or off"), std::string::npos);
    for (const char* risk : {"0", "1", "-0.1"})
      EXPECT_NE(error_of([&] { r.make(p + "(risk=" + risk + ")"); }).find("risk must be in (0, 1)"),
                std::string::npos)
          << risk;
    for (const char* hours : {"-1", "9000"})
      EXPECT_NE(error_of([&] { r.make(p + "(belief_hours=" + hours + ")"); }).find("belief_hours must be in"),
                std::string::npos)
          << hours;
    EXPECT_NE(error_of([&] { r.make(p + "(risk=nan)"); }), "");
    EXPECT_NE(error_of([&] { r.make(p + "(belief_hours=inf)"); }), "");
    EXPECT_NO_THROW(r.make(p + "(belief=point,restore=off,belief_hours=0,risk=0.2)"));
  }
  for (const auto& [spec, message] : std::vector<std::pair<std::string, std::string>>{
           {"operational(lead_hours=0)", "lead_hours must be in (0, 8784]"},
           {"operational(target_miss_m=-5)", "target_miss_m must be in (0, 1e8]"},
           {"operational(max_dv=0)", "max_dv must be in (0, 10000]"},
           {"operational(max_burns=4294967297)", "max_burns must be in 0..1000"},
           {"operational(pc=2)", "pc must be in [0, 1]"},
           {"operational(wait_days=0)", "wait_days must be at least 1 s"}})
    EXPECT_NE(error_of([&] { r.make(spec); }).find(message), std::string::npos) << spec;
  // A Pc trigger is a probability, as threshold's pc is.
  for (const char* spec : {"nlopt(trigger=2)", "cem(trigger=2)", "nlopt(trigger=-1e-9)"})
    EXPECT_NE(error_of([&] { r.make(spec); }).find("trigger must be in [0, 1]"), std::string::npos) << spec;
  // Checked before it is narrowed to int: 2^32 + 1 must not pass as 1.
  for (const char* spec : {"nlopt(candidates=4294967297)", "cem(candidates=4294967297)"})
    EXPECT_NE(error_of([&] { r.make(spec); }).find("candidates must be in 1..50"), std::string::npos) << spec;
  // drqn runs a model; its training parameters belong to `cambench train`.
  EXPECT_NE(error_of([&] { r.make("drqn"); }).find("parameter 'model' is needed"), std::string::npos);
  EXPECT_NE(error_of([&] { r.make("drqn(model=m.json,lr=1e-3)"); }).find("'lr' is for training"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              DrqnOptions::from_config(r.configure("drqn(initial_state=random)"));
            }).find("zero or stored"),
            std::string::npos);
  EXPECT_NE(error_of([&] { DrqnOptions::from_config(r.configure("drqn(tau=0)")); }).find("tau"),
            std::string::npos);
  EXPECT_EQ(DrqnOptions::from_config(r.configure("drqn(lr=1e-3,initial_state=stored)")).learning_rate, 1e-3);
  // Integers are range-checked before they are narrowed: 2^32 + 1 must not pass as 1.
  EXPECT_EQ(error_of([&] { DrqnOptions::from_config(r.configure("drqn(hidden=4294967297)")); }),
            "drqn: parameter 'hidden' must be in 1..4096, got 4294967297");
  EXPECT_EQ(error_of([&] { DrqnOptions::from_config(r.configure("drqn(replay=-4294967295)")); }),
            "drqn: parameter 'replay' must be in 1..1000000000, got -4294967295");
  EXPECT_NE(error_of([&] { DrqnOptions::from_config(r.configure("drqn(train_every=4294967300)")); }), "");
  EXPECT_EQ(DrqnOptions::from_config(r.configure("drqn(hidden=4096,burn_in=100000)")).hidden, 4096);
}

TEST(PolicyRegistryTest, DuplicateAndBadRegistrationsFail) {
  PolicyRegistry r;
  register_builtin_policies(r);
  EXPECT_EQ(error_of([&] { register_builtin_policies(r); }), "policy 'noop' is already registered");
  PolicyInfo bad{"bad",
                 "",
                 {{"x", PolicyParameter::Type::kInteger, "1.5", ""}},
                 [](const PolicyConfig&) -> std::unique_ptr<Policy> { return nullptr; }};
  EXPECT_NE(error_of([&] { r.add(bad); }).find("'x'"), std::string::npos);
  EXPECT_EQ(r.names(), (std::vector<std::string>{"blind", "cem", "drqn", "nlopt", "noop", "operational",
                                                 "random", "threshold"}));
}

TEST(PolicyRegistryTest, DefaultsAndGivenValues) {
  const PolicyRegistry& r = global_policy_registry();
  const PolicyConfig defaults = r.configure("noop");
  EXPECT_EQ(defaults.number("wait_days"), 0.01);
  const PolicyConfig given = r.configure(" noop ( wait_days = -1 ) ");
  EXPECT_EQ(given.number("wait_days"), -1.0);
  EXPECT_EQ(given.spec().to_string(), "noop(wait_days=-1)");
  auto policy = r.make(given);
  policy->reset({});
  const Action a = policy->act({});
  EXPECT_EQ(a.dv_mps, Vec3::Zero());
  EXPECT_EQ(a.wait_s, -86400.0);
}

}  // namespace
}  // namespace cambench
