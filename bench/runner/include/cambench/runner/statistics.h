// Summary statistics of a benchmark run (design §11): interquartile mean, Wilson intervals, probability
// of improvement and seeded bootstrap confidence intervals over scenarios and seeds.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

namespace cambench {

struct Interval {
  double low = 0.0;
  double high = 0.0;
};

inline constexpr double kZ95 = 1.959963984540054;  // two-sided 95 % normal quantile

double mean(std::span<const double> values);
double median(std::span<const double> values);
// Mean of the middle half: floor(n/4) values dropped at each end (scipy's trim_mean(x, 0.25), as in
// rliable). Robust to a few outliers, less noisy than the median.
double interquartile_mean(std::span<const double> values);
// The p-quantile with linear interpolation between order statistics (R's type 7).
double quantile(std::vector<double> values, double p);

// Wilson score interval of a proportion successes / n.
Interval wilson_interval(long successes, long n, double z = kZ95);

// P(a > b) over pairs; ties count one half, and values closer than `tie_relative` of their magnitude
// are ties (integration round-off moves a return in its 9th digit with the decision schedule alone).
inline constexpr double kTieRelative = 1e-6;
double probability_of_improvement(std::span<const double> a, std::span<const double> b,
                                  double tie_relative = kTieRelative);

// A cluster bootstrap: each resample draws the groups (scenarios) with replacement and keeps every
// member (seed) of a drawn group; `statistic` is applied to the indices {group, member} of the
// resample. Percentile interval at `level`; deterministic for a seed. Scenarios, not seeds, are the
// sampling unit: a bank is a sample of its generator's scenarios, and a scenario's seeds are not
// independent of each other. (Resampling seeds within fixed scenarios, rliable's "stratified"
// bootstrap, gives a zero-width interval with one seed per scenario; resampling at both levels
// overstates the variance, by 1.75x for 4 independent seeds per scenario.)
struct BootstrapOptions {
  int resamples = 2000;           // 1..1e6
  std::uint64_t seed = 20231002;  // fixed: the CIs of a result table do not move between runs
  double level = 0.95;            // in (0, 1)
  bool IsValid(std::string* error) const;
};
struct Pick {
  int group;
  int member;
};
Interval bootstrap_interval(const std::vector<int>& group_sizes,
                            const std::function<double(const std::vector<Pick>&)>& statistic,
                            const BootstrapOptions& options = {});

// A crossed bootstrap (Owen's "pigeonhole" bootstrap) for results of several trained models on the same
// scenarios: each resample draws `models` models and `scenarios` scenarios with replacement,
// independently, and `statistic` is applied to the drawn indices (a scenario's seeds stay together).
// Both sources of variation enter the interval: training seeds, and the bank's sample of scenarios.
Interval crossed_bootstrap_interval(
    int models, int scenarios,
    const std::function<double(const std::vector<int>& models, const std::vector<int>& scenarios)>& statistic,
    const BootstrapOptions& options = {});

}  // namespace cambench
