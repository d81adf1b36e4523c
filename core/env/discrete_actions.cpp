#include "cambench/env/discrete_actions.h"

#include <algorithm>
#include <array>
#include <stdexcept>

#include "cambench/base/format.h"
#include "cambench/base/spec_string.h"

namespace cambench {

namespace {

// |dv| of each discrete action, for keeping to the fuel left.
const std::array<double, kDiscreteActionCount>& action_dv_mps() {
  static const std::array<double, kDiscreteActionCount> table = [] {
    std::array<double, kDiscreteActionCount> t{};
    for (int a = 0; a < kDiscreteActionCount; ++a)
      t[static_cast<std::size_t>(a)] = discrete_action(a).dv_mps.norm();
    return t;
  }();
  return table;
}

}  // namespace

int argmax(const float* q, int n) {
  int best = 0;
  for (int a = 1; a < n; ++a) {
    if (q[a] > q[best]) best = a;
  }
  return best;
}

int feasible_argmax(const float* q, double fuel_left_mps) {
  const auto& dv = action_dv_mps();
  int best = 0;
  for (int a = 1; a < kDiscreteActionCount; ++a) {
    if (dv[static_cast<std::size_t>(a)] <= fuel_left_mps && q[a] > q[best]) best = a;
  }
  return best;
}

int feasible_random(Random& random, double fuel_left_mps) {
  const auto& dv = action_dv_mps();
  for (;;) {
    const int a = static_cast<int>(random.next_u64() % kDiscreteActionCount);
    if (dv[static_cast<std::size_t>(a)] <= fuel_left_mps) return a;
  }
}

int feasible_random_factored(Random& random, double fuel_left_mps) {
  // The no-burn actions are iR = iT = iN = 0: indices 0..4 (the wait).
  static const double smallest_burn_mps =
      *std::min_element(action_dv_mps().begin() + 5, action_dv_mps().end());
  if (random.uniform() < 0.5 || !(smallest_burn_mps <= fuel_left_mps))
    return static_cast<int>(random.next_u64() % 5);
  for (;;) {
    const int a = static_cast<int>(random.next_u64() % kDiscreteActionCount);
    if (a >= 5 && action_dv_mps()[static_cast<std::size_t>(a)] <= fuel_left_mps) return a;
  }
}

int feasible_argmax(const float* q, double fuel_left_mps, std::span<const int> allowed) {
  if (allowed.empty()) return feasible_argmax(q, fuel_left_mps);
  const auto& dv = action_dv_mps();
  int best = -1;
  for (int a : allowed) {
    if (dv[static_cast<std::size_t>(a)] <= fuel_left_mps && (best < 0 || q[a] > q[best])) best = a;
  }
  return best;  // a no-burn action is allowed and always fits
}

int feasible_random(Random& random, double fuel_left_mps, std::span<const int> allowed) {
  if (allowed.empty()) return feasible_random(random, fuel_left_mps);
  std::vector<int> fits;
  for (int a : allowed) {
    if (action_dv_mps()[static_cast<std::size_t>(a)] <= fuel_left_mps) fits.push_back(a);
  }
  return fits[random.next_u64() % fits.size()];
}

int feasible_random_factored(Random& random, double fuel_left_mps, std::span<const int> allowed) {
  if (allowed.empty()) return feasible_random_factored(random, fuel_left_mps);
  std::vector<int> coasts, burns;
  for (int a : allowed) {
    const double dv = action_dv_mps()[static_cast<std::size_t>(a)];
    if (dv == 0.0)
      coasts.push_back(a);
    else if (dv <= fuel_left_mps)
      burns.push_back(a);
  }
  if (random.uniform() < 0.5 || burns.empty()) return coasts[random.next_u64() % coasts.size()];
  return burns[random.next_u64() % burns.size()];
}

std::vector<int> parse_action_set(const std::string& text, const std::string& what) {
  if (text == "all") return {};
  std::vector<int> out;
  for (std::string_view part : split(text, '+')) {
    long long a = -1;
    try {
      a = parse_integer(part, what);
    } catch (const std::invalid_argument&) {
    }
    if (a < 0 || a >= kDiscreteActionCount)
      throw std::invalid_argument(what + ": " + quoted_value(part) +
                                  " is not an action index in 0..624 (actions: all or indices joined by +)");
    out.push_back(static_cast<int>(a));
  }
  std::sort(out.begin(), out.end());
  if (std::adjacent_find(out.begin(), out.end()) != out.end())
    throw std::invalid_argument(what + ": an action index is repeated in " + quoted_value(text));
  if (out.front() >= 5)
    throw std::invalid_argument(what + ": " + quoted_value(text) + " has no no-burn action (indices 0..4)");
  return out;
}

std::string action_set_text(std::span<const int> allowed) {
  if (allowed.empty()) return "all";
  std::string out;
  for (int a : allowed) {
    if (!out.empty()) out += '+';
    out += std::to_string(a);
  }
  return out;
}

}  // namespace cambench
