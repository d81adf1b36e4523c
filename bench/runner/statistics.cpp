#include "cambench/runner/statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "cambench/base/random.h"

namespace cambench {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

int uniform_index(Random& rng, int n) { return std::min(n - 1, static_cast<int>(rng.uniform() * n)); }
}  // namespace

bool BootstrapOptions::IsValid(std::string* error) const {
  const auto fail = [&](const char* why) {
    if (error) *error = why;
    return false;
  };
  if (resamples < 1 || resamples > 1'000'000) return fail("bootstrap resamples: must be in 1..1e6");
  if (!(level > 0.0 && level < 1.0)) return fail("bootstrap level: must be in (0, 1)");
  return true;
}

double mean(std::span<const double> values) {
  if (values.empty()) return kNaN;
  double sum = 0.0;
  for (double v : values) sum += v;
  return sum / static_cast<double>(values.size());
}

double median(std::span<const double> values) {
  return quantile(std::vector<double>(values.begin(), values.end()), 0.5);
}

double interquartile_mean(std::span<const double> values) {
  if (values.empty()) return kNaN;
  std::vector<double> sorted(values.begin(), values.end());
  std::sort(sorted.begin(), sorted.end());
  const std::size_t cut = sorted.size() / 4;
  return mean(std::span<const double>(sorted).subspan(cut, sorted.size() - 2 * cut));
}

double quantile(std::vector<double> values, double p) {
  if (values.empty()) return kNaN;
  std::sort(values.begin(), values.end());
  const double h = (static_cast<double>(values.size()) - 1.0) * p;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (h - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

Interval wilson_interval(long successes, long n, double z) {
  if (n <= 0) return {kNaN, kNaN};
  const double nn = static_cast<double>(n);
  const double p = static_cast<double>(successes) / nn;
  const double z2 = z * z;
  const double centre = (p + z2 / (2 * nn)) / (1 + z2 / nn);
  const double half = z / (1 + z2 / nn) * std::sqrt(p * (1 - p) / nn + z2 / (4 * nn * nn));
  // At 0 or n successes the interval ends exactly at 0 or 1 (the formula gives it up to rounding).
  return {successes == 0 ? 0.0 : std::max(0.0, centre - half),
          successes == n ? 1.0 : std::min(1.0, centre + half)};
}

double probability_of_improvement(std::span<const double> a, std::span<const double> b, double tie_relative) {
  if (a.size() != b.size()) throw std::invalid_argument("probability of improvement needs paired samples");
  if (a.empty()) return kNaN;
  double wins = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const bool tie = std::abs(a[k] - b[k]) <= tie_relative * std::max(std::abs(a[k]), std::abs(b[k]));
    wins += tie ? 0.5 : (a[k] > b[k] ? 1.0 : 0.0);
  }
  return wins / static_cast<double>(a.size());
}

Interval bootstrap_interval(const std::vector<int>& group_sizes,
                            const std::function<double(const std::vector<Pick>&)>& statistic,
                            const BootstrapOptions& options) {
  const int groups = static_cast<int>(group_sizes.size());
  if (groups == 0) return {kNaN, kNaN};
  Random rng(options.seed);
  std::vector<double> estimates;
  estimates.reserve(static_cast<std::size_t>(options.resamples));
  std::vector<Pick> picks;
  for (int r = 0; r < options.resamples; ++r) {
    picks.clear();
    for (int g = 0; g < groups; ++g) {
      const int group = uniform_index(rng, groups);
      const int size = group_sizes[static_cast<std::size_t>(group)];
      for (int m = 0; m < size; ++m) picks.push_back({group, m});
    }
    estimates.push_back(statistic(picks));
  }
  const double tail = (1.0 - options.level) / 2.0;
  return {quantile(estimates, tail), quantile(std::move(estimates), 1.0 - tail)};
}

Interval crossed_bootstrap_interval(
    int models, int scenarios,
    const std::function<double(const std::vector<int>& models, const std::vector<int>& scenarios)>& statistic,
    const BootstrapOptions& options) {
  if (models == 0 || scenarios == 0) return {kNaN, kNaN};
  Random rng(options.seed);
  std::vector<double> estimates;
  estimates.reserve(static_cast<std::size_t>(options.resamples));
  std::vector<int> m(static_cast<std::size_t>(models)), s(static_cast<std::size_t>(scenarios));
  for (int r = 0; r < options.resamples; ++r) {
    for (int& k : m) k = uniform_index(rng, models);
    for (int& k : s) k = uniform_index(rng, scenarios);
    estimates.push_back(statistic(m, s));
  }
  const double tail = (1.0 - options.level) / 2.0;
  return {quantile(estimates, tail), quantile(std::move(estimates), 1.0 - tail)};
}

}  // namespace cambench
