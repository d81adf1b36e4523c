// SGP4 micro-benchmarks: evaluations per second for a near-earth and
// a resonant deep-space element set of Vallado's verification set, the initialisation, and screening
// one object against the whole Fengyun-1C debris cloud over a day.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "cambench/astro/screening.h"
#include "cambench/astro/sgp4.h"

namespace cambench {
namespace {

// Vallado's 28057 (near earth, 14.35 rev/day) and 08195 (Molniya 2-14, the 12 h resonance).
const TwoLineElementSet& near_earth() {
  static const TwoLineElementSet tle =
      parse_tle("1 28057U 03049A   06177.78615833  .00000060  00000-0  35940-4 0  1836",
                "2 28057  98.4283 247.6961 0000884  88.1964 271.9322 14.35478080140550");
  return tle;
}
const TwoLineElementSet& molniya() {
  static const TwoLineElementSet tle =
      parse_tle("1 08195U 75081A   06176.33215444  .00000099  00000-0  11873-3 0   813",
                "2 08195  64.1586 279.0717 6877146 264.7651  20.2257  2.00491383225656");
  return tle;
}

// One evaluation per iteration, stepping a minute at a time through a day (then starting again), so
// that the Kepler solve and the resonance integration see the usual spread of states.
void evaluate(benchmark::State& state, const TwoLineElementSet& (*tle)()) {
  const Sgp4 sgp4(tle());
  double minutes = 0.0;
  for (auto _ : state) {
    const Sgp4State s = sgp4.evaluate_minutes(minutes);
    benchmark::DoNotOptimize(s);
    minutes = minutes >= 1440.0 ? 0.0 : minutes + 1.0;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK_CAPTURE(evaluate, near_earth, near_earth)->Name("BM_Sgp4/near_earth");
BENCHMARK_CAPTURE(evaluate, deep_space_resonant, molniya)->Name("BM_Sgp4/deep_space_resonant");

void BM_Sgp4Initialise(benchmark::State& state) {
  const TwoLineElementSet& tle = state.range(0) == 0 ? near_earth() : molniya();
  for (auto _ : state) {
    const Sgp4 sgp4(tle);
    benchmark::DoNotOptimize(sgp4);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Sgp4Initialise)->Arg(0)->Arg(1);

// NOAA 19 (its 2023 set carried back to the cloud's epoch) against the 2,686 sets of the Fengyun-1C
// snapshot over one day from 2021-10-02, threshold 10 km, one thread. Reading the file is not timed.
void BM_ScreenFengyunCloudOneDay(benchmark::State& state) {
  const std::filesystem::path tle = std::filesystem::path(CAMBENCH_DATA_DIR) / "tle";
  const std::vector<TwoLineElementSet> cloud = read_tle_file(tle / "fengyun-1c-debris.txt");
  TwoLineElementSet noaa19;
  for (const TwoLineElementSet& t : read_tle_file(tle / "active-2023-185.txt")) {
    if (t.catalog_number == 33591) noaa19 = t;
  }
  ScreeningOptions options;
  options.start_mjd2000 = 7945.0;  // 2021-10-02T00:00 UTC
  options.threshold_m = 10e3;
  ScreeningSummary summary;
  for (auto _ : state) {
    const ScreeningResult result = screen_conjunctions(noaa19, cloud, options);
    summary = result.summary;
    benchmark::DoNotOptimize(result);
  }
  state.counters["objects"] = static_cast<double>(cloud.size());
  state.counters["conjunctions"] = static_cast<double>(summary.conjunctions);
  state.counters["past_shell_filter"] = static_cast<double>(summary.passed_shell_filter);
  state.counters["sgp4_evaluations"] = static_cast<double>(summary.sgp4_evaluations);
  state.SetItemsProcessed(state.iterations() * static_cast<long>(cloud.size()));
}
// Real time: the screening runs on a worker thread while this one waits.
BENCHMARK(BM_ScreenFengyunCloudOneDay)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace cambench
