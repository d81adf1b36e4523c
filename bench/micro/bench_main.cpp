// Google Benchmark entry point that records library versions in the JSON context.
#include <benchmark/benchmark.h>
#include <sundials/sundials_config.h>

#include <Eigen/Core>
#include <string>

int main(int argc, char** argv) {
  benchmark::AddCustomContext("sundials", SUNDIALS_VERSION);
  benchmark::AddCustomContext("eigen", std::to_string(EIGEN_WORLD_VERSION) + "." +
                                           std::to_string(EIGEN_MAJOR_VERSION) + "." +
                                           std::to_string(EIGEN_MINOR_VERSION));
#ifdef __VERSION__
  benchmark::AddCustomContext("compiler", __VERSION__);
#endif
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
