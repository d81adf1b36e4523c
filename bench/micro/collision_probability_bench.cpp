// Collision-probability micro-benchmarks: the circle method on typical and hard planes, the closed
// forms, and Monte Carlo throughput.
#include <benchmark/benchmark.h>

#include "cambench/conjunction/collision_probability.h"

namespace cambench {
namespace {

void pc_circle_plane(benchmark::State& state, EncounterPlane plane) {
  double pc = 0.0;
  for (auto _ : state) {
    pc = pc_circle(plane).pc;
    benchmark::DoNotOptimize(pc);
  }
  state.counters["pc"] = pc;
}
// Chan01 (typical: sigmas >> HBR), Chan08 (3e-27), an aspect ratio of 1e6, a Pc of 9e-293.
BENCHMARK_CAPTURE(pc_circle_plane, chan01, EncounterPlane::from_sigmas(0, 10, 25, 50, 5));
BENCHMARK_CAPTURE(pc_circle_plane, chan08, EncounterPlane::from_sigmas(10000, 0, 1000, 3000, 10));
BENCHMARK_CAPTURE(pc_circle_plane, aspect_1e6, EncounterPlane::from_sigmas(25, 0, 10, 1e-5, 10));
BENCHMARK_CAPTURE(pc_circle_plane, pc_9e_293, EncounterPlane::from_sigmas(22.5, 30, 1, 1, 1));

void BM_PcSquare(benchmark::State& state) {
  const EncounterPlane plane = EncounterPlane::from_sigmas(0, 10, 25, 50, 5);
  for (auto _ : state) benchmark::DoNotOptimize(pc_square_equal_area(plane).pc);
}
BENCHMARK(BM_PcSquare);

void BM_PcChan(benchmark::State& state) {
  const EncounterPlane plane = EncounterPlane::from_sigmas(0, 10, 25, 50, 5);
  for (auto _ : state) benchmark::DoNotOptimize(pc_chan(plane).pc);
}
BENCHMARK(BM_PcChan);

void BM_PcChenBai(benchmark::State& state) {
  const CartesianState p{Vec3(3126018.8, 5227146.1, -2891302.9), Vec3(-3298.0, 4758.7, 5054.3)};
  const CartesianState s{Vec3(3124368.5, 5226004.2, -2889944.6), Vec3(-7772.6, 1930.8, -2758.0)};
  const Vec3 s1(554.8968, 6185.655, 1943.3925), s2(871.7616, 12306.207, 921.0618);
  for (auto _ : state) benchmark::DoNotOptimize(pc_chen_bai(p, s1, 100.0, s, s2, 0.13).pc);
}
BENCHMARK(BM_PcChenBai);

void BM_PcMonteCarlo(benchmark::State& state) {
  const EncounterPlane plane = EncounterPlane::from_sigmas(0, 10, 25, 50, 5);
  MonteCarloOptions options;
  options.samples = 1'000'000;
  for (auto _ : state) benchmark::DoNotOptimize(pc_monte_carlo(plane, options).pc);
  state.SetItemsProcessed(state.iterations() * options.samples);
}
BENCHMARK(BM_PcMonteCarlo)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace cambench
