// Propagation micro-benchmarks: force-model evaluation, one-day propagations with
// their accuracy, and the episode pattern (1 protected + 3 debris, closest approaches, 100 stops).
#include <benchmark/benchmark.h>

#include <cmath>

#include "cambench/astro/kepler.h"
#include "cambench/astro/propagator.h"
#include "cambench/testing/test_support.h"

namespace cambench {
namespace {

constexpr double kDay = 86400.0;
const Constants& egm96() { return constants_by_name("egm96"); }
const CartesianState& leo() {
  static const CartesianState s = elements_to_state({6.9e6, 0.005, 1.2, 0.4, 0.6, 2.0}, egm96().mu_m3ps2);
  return s;
}

// Force-model evaluation at a LEO state.
void acceleration(benchmark::State& state, const char* spec) {
  const ForceModel model = ForceModel::parse(spec, egm96());
  Vec3 r = leo().position_m, v = leo().velocity_mps;
  for (auto _ : state) {
    benchmark::DoNotOptimize(r);
    Vec3 a = model.acceleration(r, v);
    benchmark::DoNotOptimize(a);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK_CAPTURE(acceleration, j2, "j2");
BENCHMARK_CAPTURE(acceleration, zonal6, "zonal");
BENCHMARK_CAPTURE(acceleration, j2_drag, "j2+drag");

void BM_AccelerationJacobianJ2(benchmark::State& state) {
  const ForceModel model = ForceModel::parse("j2", egm96());
  Vec3 r = leo().position_m, v = leo().velocity_mps, a;
  Mat3 dr, dv;
  for (auto _ : state) {
    benchmark::DoNotOptimize(r);
    model.acceleration_jacobian(r, v, model.default_drag(), &a, &dr, &dv);
    benchmark::DoNotOptimize(dr);
  }
}
BENCHMARK(BM_AccelerationJacobianJ2);

// One day from LEO; counters: CVODE steps, RHS evaluations and the error against a reference
// (analytic Kepler for two-body, a 1 s RK4 integration for J2). Argument: -log10(rtol).
// two_body_closed_form: the same day in closed form (KeplerOrbit; rtol does not apply).
void propagate_day(benchmark::State& state, const char* spec, PropagatorOptions::Iteration iteration,
                   bool short_vector_kernels = true,
                   PropagatorOptions::Method method = PropagatorOptions::Method::kNumerical) {
  const ForceModel model = ForceModel::parse(spec, egm96());
  const double rtol = std::pow(10.0, -static_cast<double>(state.range(0)));
  PropagatorOptions options = PropagatorOptions::for_rtol(rtol);
  options.iteration = iteration;
  options.short_vector_kernels = short_vector_kernels;
  options.method = method;
  const CartesianState reference =
      model.zonal_degree() == 0
          ? kepler_propagate(leo(), egm96().mu_m3ps2, kDay)
          : testing::rk4_j2(leo(), egm96().mu_m3ps2, egm96().radius_m, egm96().j(2), kDay, 1.0);
  PropagatorStats stats;
  double error_m = 0.0;
  for (auto _ : state) {
    Propagator p(model, 0.0, {leo()}, options);
    p.propagate_to(kDay);
    stats = p.stats();
    error_m = (p.state(0).position_m - reference.position_m).norm();
  }
  state.counters["steps"] = static_cast<double>(stats.steps);
  state.counters["rhs"] = static_cast<double>(stats.rhs_evaluations);
  state.counters["error_m"] = error_m;
}
BENCHMARK_CAPTURE(propagate_day, two_body, "two-body", PropagatorOptions::Iteration::kFixedPoint)
    ->Arg(10)
    ->Arg(12)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(propagate_day, two_body_closed_form, "two-body", PropagatorOptions::Iteration::kFixedPoint,
                  true, PropagatorOptions::Method::kAutomatic)
    ->Arg(12)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(propagate_day, j2, "j2", PropagatorOptions::Iteration::kFixedPoint)
    ->DenseRange(8, 12, 1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(propagate_day, j2_newton, "j2", PropagatorOptions::Iteration::kNewton)
    ->Arg(12)
    ->Unit(benchmark::kMillisecond);
// Baseline for the short-vector kernels: NVECTOR_SERIAL's generic ones, in the same run.
BENCHMARK_CAPTURE(propagate_day, j2_serial_kernels, "j2", PropagatorOptions::Iteration::kFixedPoint, false)
    ->Arg(12)
    ->Unit(benchmark::kMillisecond);

// The survey behind the default tolerances (docs/propagation.md): 16 LEO orbits (a 6800-8000 km,
// e <= 0.032, all inclinations), two-body for one day against Kepler. Arguments: -log10(rtol) and the
// corrector's convergence coefficient in thousandths. Counters: worst error and mean steps.
void BM_ToleranceSurvey(benchmark::State& state) {
  const double mu = egm96().mu_m3ps2;
  PropagatorOptions options =
      PropagatorOptions::for_rtol(std::pow(10.0, -static_cast<double>(state.range(0))));
  options.nonlinear_convergence_coefficient = static_cast<double>(state.range(1)) / 1000.0;
  options.method = PropagatorOptions::Method::kNumerical;
  std::vector<KeplerianElements> orbits;
  for (int o = 0; o < 16; ++o) {
    orbits.push_back(
        {6.8e6 + o * 80e3, (o % 4) * 0.01 + (o % 2) * 0.002, 0.2 + o * 0.18, 0.3 * o, 0.7 * o, 0.4 * o});
  }
  double worst_m = 0.0, steps = 0.0;
  for (auto _ : state) {
    worst_m = 0.0;
    steps = 0.0;
    for (const KeplerianElements& el : orbits) {
      Propagator p(ForceModel(egm96()), 0.0, {elements_to_state(el, mu)}, options);
      p.propagate_to(kDay);
      const CartesianState exact = elements_to_state(kepler_advance(el, mu, kDay), mu);
      worst_m = std::max(worst_m, (p.state(0).position_m - exact.position_m).norm());
      steps += static_cast<double>(p.stats().steps);
    }
  }
  state.counters["worst_error_m"] = worst_m;
  state.counters["mean_steps"] = steps / static_cast<double>(orbits.size());
}
BENCHMARK(BM_ToleranceSurvey)
    ->ArgNames({"rtol_exp", "nl_coef_milli"})
    ->Args({10, 100})
    ->Args({10, 10})
    ->Args({11, 10})
    ->Args({12, 100})
    ->Args({12, 10})
    ->Args({13, 10})
    ->Unit(benchmark::kMillisecond);

std::vector<CartesianState> episode_objects() {
  const double mu = egm96().mu_m3ps2;
  const CartesianState& p0 = leo();
  return {p0, testing::planted_debris(p0, 20000.0, 2.0, 300.0, mu),
          testing::planted_debris(p0, 50000.0, 1.0, 50.0, mu),
          testing::planted_debris(p0, 80000.0, 2.6, 900.0, mu)};
}

// The episode pattern: all four objects in one CVODE state, closest approaches watched, 100 stops
// reached exactly (CVODE's stop time) or through its interpolant. two_body_*: the same under
// point-mass gravity by CVODE and in closed form, the cost of exactness (docs/propagation.md).
void episode_pattern(benchmark::State& state, Propagator::Landing landing, const char* spec = "j2",
                     PropagatorOptions::Method method = PropagatorOptions::Method::kNumerical) {
  const ForceModel model = ForceModel::parse(spec, egm96());
  const std::vector<CartesianState> objects = episode_objects();
  PropagatorOptions options;
  options.method = method;
  std::size_t events = 0;
  PropagatorStats stats;
  for (auto _ : state) {
    Propagator p(model, 0.0, objects, options);
    p.watch_closest_approaches(0);
    events = 0;
    for (int k = 1; k <= 100; ++k) events += p.propagate_to(kDay * k / 100.0, landing).size();
    stats = p.stats();
    benchmark::DoNotOptimize(events);
  }
  state.counters["closest_approaches"] = static_cast<double>(events);
  state.counters["steps"] = static_cast<double>(stats.steps);
  state.counters["rhs"] = static_cast<double>(stats.rhs_evaluations);
}
BENCHMARK_CAPTURE(episode_pattern, exact_stops, Propagator::Landing::kExact)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(episode_pattern, interpolated_stops, Propagator::Landing::kInterpolated)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(episode_pattern, two_body_cvode, Propagator::Landing::kInterpolated, "two-body",
                  PropagatorOptions::Method::kNumerical)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(episode_pattern, two_body_closed_form, Propagator::Landing::kInterpolated, "two-body",
                  PropagatorOptions::Method::kAutomatic)
    ->Unit(benchmark::kMillisecond);

// The alternative layout: one integrator per object (no closest-approach search possible across them),
// to measure what sharing one state costs or saves.
void BM_EpisodeSeparateIntegrators(benchmark::State& state) {
  const ForceModel model = ForceModel::parse("j2", egm96());
  const std::vector<CartesianState> objects = episode_objects();
  for (auto _ : state) {
    std::vector<Propagator> props;
    props.reserve(objects.size());
    for (const CartesianState& s : objects) props.emplace_back(model, 0.0, std::vector<CartesianState>{s});
    for (int k = 1; k <= 100; ++k) {
      for (Propagator& p : props) p.propagate_to(kDay * k / 100.0);
    }
    benchmark::DoNotOptimize(props.front().state(0));
  }
}
BENCHMARK(BM_EpisodeSeparateIntegrators)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace cambench
