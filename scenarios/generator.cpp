#include "cambench/scenarios/generator.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>
#include <stdexcept>

#include "cambench/astro/constants.h"
#include "cambench/astro/kepler.h"
#include "cambench/astro/propagator.h"
#include "cambench/base/format.h"
#include "cambench/base/parallel.h"
#include "cambench/base/random.h"
#include "cambench/base/spec_string.h"
#include "cambench/env/seed_purposes.h"

namespace cambench {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

struct Field {
  const char* name;
  double GeneratorOptions::*member;
};
constexpr Field kFields[] = {
    {"n_debris", &GeneratorOptions::n_debris},
    {"window_days", &GeneratorOptions::window_days},
    {"pos_sigma_m", &GeneratorOptions::pos_sigma_m},
    {"vel_ratio_sigma", &GeneratorOptions::vel_ratio_sigma},
    {"i_t_rad", &GeneratorOptions::i_t_rad},
    {"a_min_m", &GeneratorOptions::a_min_m},
    {"a_max_m", &GeneratorOptions::a_max_m},
    {"e_max", &GeneratorOptions::e_max},
    {"radius_min_m", &GeneratorOptions::radius_min_m},
    {"radius_max_m", &GeneratorOptions::radius_max_m},
    {"fuel_mps", &GeneratorOptions::fuel_mps},
    {"debris_radius_min_m", &GeneratorOptions::debris_radius_min_m},
    {"debris_radius_max_m", &GeneratorOptions::debris_radius_max_m},
    {"epoch_mjd2000", &GeneratorOptions::epoch_mjd2000},
    {"surface_impacts", &GeneratorOptions::surface_impacts},
    {"perigee_floor_m", &GeneratorOptions::perigee_floor_m},
    {"randomised", &GeneratorOptions::randomised},
};

// Scenarios are made in fixed batches of consecutive indices whose objects share integrations of up
// to kObjectsPerIntegration objects: a scenario depends on its batch (nothing outside indices
// 256 m .. 256 m + 255), not on the bank's size or the thread count. The sizes were measured
// (bench/micro/generator_bench.cpp, docs/bank.md): larger batches leave fewer objects carried past
// their need; larger integrations stop fitting CVODE's history in the processor's cache.
constexpr std::int64_t kBatchSize = 256;
constexpr std::size_t kObjectsPerIntegration = 48;

double uniform(Random& rng, double lo, double hi) { return lo + (hi - lo) * rng.uniform(); }

bool is_flag(double x) { return x == 0.0 || x == 1.0; }

}  // namespace

std::vector<std::string> GeneratorOptions::parameter_names() {
  std::vector<std::string> names;
  for (const Field& f : kFields) names.emplace_back(f.name);
  names.emplace_back("force_model");
  return names;
}

void GeneratorOptions::set(const std::string& name, const std::string& value) {
  if (name == "force_model") {
    (void)ForceModel::parse(value);  // validates
    force_model = value;
    return;
  }
  for (const Field& f : kFields) {
    if (name == f.name) {
      this->*(f.member) = parse_finite_double(value, name);
      return;
    }
  }
  throw std::invalid_argument("unknown generator parameter " + quoted_value(name) +
                              " (valid: " + join_names(parameter_names()) + ")");
}

std::vector<std::pair<std::string, double>> GeneratorOptions::numeric_parameters() const {
  std::vector<std::pair<std::string, double>> out;
  for (const Field& f : kFields) out.emplace_back(f.name, this->*(f.member));
  return out;
}

bool GeneratorOptions::IsValid(std::string* error) const {
  const auto fail = [error](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  if (!(n_debris >= 0 && n_debris <= 100 && n_debris == std::floor(n_debris)))
    return fail("n_debris must be a whole number in 0..100");
  if (!(window_days > 0 && window_days <= 30)) return fail("window_days must be in (0, 30]");
  if (!(pos_sigma_m >= 0)) return fail("pos_sigma_m must not be negative");
  if (!(vel_ratio_sigma >= 0 && vel_ratio_sigma < 0.5)) return fail("vel_ratio_sigma must be in [0, 0.5)");
  if (!(i_t_rad >= 0 && i_t_rad < kPi / 2)) return fail("i_t_rad must be in [0, pi/2)");
  if (!(a_min_m > 0 && a_min_m <= a_max_m)) return fail("need 0 < a_min_m <= a_max_m");
  if (!(e_max >= 0 && e_max < 1)) return fail("e_max must be in [0, 1)");
  if (!(a_min_m * (1 - e_max) > constants_by_name("egm96").radius_m))
    return fail("a_min_m (1 - e_max) is below the Earth's surface");
  if (!(radius_min_m > 0 && radius_min_m <= radius_max_m))
    return fail("need 0 < radius_min_m <= radius_max_m");
  if (!(debris_radius_min_m > 0 && debris_radius_min_m <= debris_radius_max_m)) {
    return fail("need 0 < debris_radius_min_m <= debris_radius_max_m");
  }
  if (!(fuel_mps >= 0)) return fail("fuel_mps must not be negative");
  if (!is_flag(surface_impacts)) return fail("surface_impacts must be 0 or 1");
  if (!is_flag(randomised)) return fail("randomised must be 0 or 1");
  if (!(perigee_floor_m > 0)) return fail("perigee_floor_m must be positive");
  return true;
}

namespace {

// Everything about one scenario that is drawn before any propagation.
struct PlantedDebris {
  double tc_s;
  Vec3 offset_m;
  double theta_rad, speed_ratio, radius_m;
};
struct Draft {
  std::int64_t index = 0;
  GeneratorOptions options;  // after the randomised mode's draws
  Scenario scenario;         // the protected object only
  std::vector<PlantedDebris> planted;
};

Draft draft_scenario(const GeneratorOptions& base, std::uint64_t master_seed, std::int64_t index) {
  Draft d;
  d.index = index;
  GeneratorOptions& o = d.options;
  o = base;
  if (o.randomised == 1.0) {
    Random meta(
        derive_seed(master_seed, static_cast<std::uint64_t>(index), seed_purpose::kRandomisedParameters));
    o.n_debris = 1.0 + std::floor(5.0 * meta.uniform());
    o.window_days = uniform(meta, 0.5, 2.0);
    o.pos_sigma_m = uniform(meta, 0.0, 3000.0);
    o.vel_ratio_sigma = uniform(meta, 0.0, 0.1);
    o.i_t_rad = uniform(meta, 0.2, 0.8);
  }
  Random rng(derive_seed(master_seed, static_cast<std::uint64_t>(index), seed_purpose::kScenario));
  const Constants& constants = constants_by_name("egm96");
  const double mu = constants.mu_m3ps2;
  const double window_s = o.window_days * 86400.0;

  Scenario& s = d.scenario;
  s.id = "gen-" + std::to_string(master_seed) + "-" + std::to_string(index);
  s.epoch_mjd2000 = o.epoch_mjd2000;
  s.duration_s = window_s;
  s.force_model = ForceModel::parse(o.force_model, constants).spec();
  s.constants = constants.name;
  s.mu_m3ps2 = mu;
  s.surface_impacts = o.surface_impacts == 1.0;
  const KeplerianElements el{uniform(rng, o.a_min_m, o.a_max_m), uniform(rng, 0.0, o.e_max),
                             uniform(rng, 0.0, kTwoPi),          uniform(rng, 0.0, kTwoPi),
                             uniform(rng, 0.0, kTwoPi),          uniform(rng, 0.0, kTwoPi)};
  ScenarioObject protected_object{"PROTECTED",
                                  elements_to_state(el, mu),
                                  uniform(rng, o.radius_min_m, o.radius_max_m),
                                  o.fuel_mps,
                                  {},
                                  0.0,
                                  {}};
  s.objects.push_back(std::move(protected_object));
  // The debris' random numbers in index order, so that they do not depend on the propagation.
  const int n = static_cast<int>(o.n_debris);
  d.planted.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    PlantedDebris p;
    p.tc_s = uniform(rng, 0.0, window_s);
    p.offset_m = Vec3(rng.normal(), rng.normal(), rng.normal()) * o.pos_sigma_m;
    p.theta_rad = rng.uniform() < 0.5 ? uniform(rng, o.i_t_rad, kPi - o.i_t_rad)
                                      : uniform(rng, kPi + o.i_t_rad, kTwoPi - o.i_t_rad);
    p.speed_ratio = 1.0 + o.vel_ratio_sigma * rng.normal();
    p.radius_m = uniform(rng, o.debris_radius_min_m, o.debris_radius_max_m);
    d.planted.push_back(p);
  }
  return d;
}

// The debris planted at `protected_at_tc`: the protected velocity rotated by theta in the plane of v_p
// and w = r_debris x v_p, scaled by the speed ratio. With a solid Earth the speed ratio is drawn
// again (from the debris' own stream) until the orbit keeps its perigee above the floor, so the
// ratio then follows the truncated normal.
CartesianState debris_at_collision(const Draft& d, std::uint64_t master_seed, int k,
                                   const CartesianState& protected_at_tc) {
  const PlantedDebris& p = d.planted[static_cast<std::size_t>(k)];
  const double mu = d.scenario.mu_m3ps2;
  CartesianState debris;
  debris.position_m = protected_at_tc.position_m + p.offset_m;
  const Vec3& vp = protected_at_tc.velocity_mps;
  const Vec3 w = debris.position_m.cross(vp).normalized();
  const Vec3 v = std::cos(p.theta_rad) * vp + vp.norm() * std::sin(p.theta_rad) * w;
  double ratio = p.speed_ratio;
  if (d.scenario.surface_impacts) {
    Random redraw(derive_seed(master_seed, static_cast<std::uint64_t>(d.index),
                              seed_purpose::kDebrisBase + static_cast<std::uint64_t>(k)));
    const auto perigee_clear = [&](const Vec3& velocity) {
      try {
        const KeplerianElements e = state_to_elements({debris.position_m, velocity}, mu);
        return e.a_m * (1.0 - e.e) > d.options.perigee_floor_m;
      } catch (const std::invalid_argument&) {
        return false;  // not a closed orbit
      }
    };
    for (int attempt = 0;; ++attempt) {
      if (perigee_clear(v * ratio)) break;
      if (attempt == 1000) {
        throw std::runtime_error("no orbit above the perigee floor in 1000 draws");
      }
      ratio = 1.0 + d.options.vel_ratio_sigma * redraw.normal();
    }
  }
  debris.velocity_mps = v * ratio;
  return debris;
}

// One object to carry from t = 0 through its sample times (all of one sign, in order of |t|).
struct Track {
  CartesianState start;
  std::vector<double> times_s;
  std::vector<CartesianState> states;  // out: the state at each sample time
  std::string error;                   // out: why it could not be carried, or empty
};

// Carries one group of tracks in one CVODE state, visiting each at its own sample times.
void integrate_group(const ForceModel& model, const PropagatorOptions& options,
                     std::span<Track* const> group) {
  struct Sample {
    double t_s;
    std::size_t track, k;
  };
  std::vector<Sample> samples;
  for (std::size_t j = 0; j < group.size(); ++j) {
    for (std::size_t k = 0; k < group[j]->times_s.size(); ++k)
      samples.push_back({group[j]->times_s[k], j, k});
  }
  std::stable_sort(samples.begin(), samples.end(),
                   [](const Sample& a, const Sample& b) { return std::abs(a.t_s) < std::abs(b.t_s); });
  std::vector<double> grid(samples.size());
  std::vector<CartesianState> starts(group.size());
  for (std::size_t i = 0; i < samples.size(); ++i) grid[i] = samples[i].t_s;
  for (std::size_t j = 0; j < group.size(); ++j) {
    starts[j] = group[j]->start;
    group[j]->states.resize(group[j]->times_s.size());
  }
  Propagator propagator(model, 0.0, std::move(starts), options);
  std::size_t next = 0;
  propagator.sample(grid, [&](double, const std::vector<CartesianState>& states) {
    const Sample& at = samples[next++];
    group[at.track]->states[at.k] = states[at.track];
  });
}

// Carries every track, in groups of up to kObjectsPerIntegration objects sharing one CVODE state
// (CVODE's cost per step hardly grows with the state, docs/bank.md). Tracks are grouped by how far
// they go, so that few are carried past their last sample time. The force models are autonomous, so
// a track may start at t = 0 whatever epoch its state belongs to.
void integrate_tracks(const ForceModel& model, const PropagatorOptions& options, std::vector<Track>& tracks) {
  std::vector<Track*> order;
  for (Track& t : tracks) {
    if (!t.times_s.empty()) order.push_back(&t);
  }
  std::stable_sort(order.begin(), order.end(), [](const Track* a, const Track* b) {
    return std::abs(a->times_s.back()) < std::abs(b->times_s.back());
  });
  for (std::size_t first = 0; first < order.size(); first += kObjectsPerIntegration) {
    const std::span<Track* const> group(order.data() + first,
                                        std::min(kObjectsPerIntegration, order.size() - first));
    try {
      integrate_group(model, options, group);
    } catch (const PropagationError&) {
      // Shared, a track is carried past its own last sample time and may meet the ground where alone
      // it would not: then each is carried alone, and a failure there is the track's own.
      for (Track* t : group) {
        try {
          integrate_group(model, options, std::span<Track* const>(&t, 1));
        } catch (const PropagationError& e) {
          t->error = e.what();
        }
      }
    }
  }
}

// The scenarios of one batch, or for each the reason it could not be made. A failed scenario leaves
// the others as they are, so a bank that stops before it does not see it.
struct Batch {
  std::vector<Scenario> scenarios;
  std::vector<std::string> errors;  // "" where the scenario was made
};

// Scenarios first_index .. first_index + kBatchSize - 1: all protected objects forward through their
// collision times, then all debris back to the epoch, each in shared integrations.
Batch generate_batch(const GeneratorOptions& base, std::uint64_t master_seed, std::int64_t first_index) {
  std::vector<Draft> drafts;
  drafts.reserve(static_cast<std::size_t>(kBatchSize));
  for (std::int64_t i = 0; i < kBatchSize; ++i)
    drafts.push_back(draft_scenario(base, master_seed, first_index + i));
  const ForceModel model = ForceModel::parse(drafts.front().scenario.force_model);
  PropagatorOptions options;
  options.error_norm = PropagatorOptions::ErrorNorm::kWorstObject;
  // CVODE for two-body banks too: the closed form would change their bytes (a version 3).
  options.method = PropagatorOptions::Method::kNumerical;
  Batch batch;
  batch.errors.resize(drafts.size());

  // Forward: each protected object through its debris' collision times, in time order.
  std::vector<Track> forward(drafts.size());
  std::vector<std::vector<std::size_t>> order_of(drafts.size());  // debris k of each sample time
  for (std::size_t j = 0; j < drafts.size(); ++j) {
    const Draft& d = drafts[j];
    std::vector<std::size_t>& order = order_of[j];
    order.resize(d.planted.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return d.planted[a].tc_s < d.planted[b].tc_s; });
    forward[j].start = d.scenario.objects.front().state;
    for (std::size_t k : order) forward[j].times_s.push_back(d.planted[k].tc_s);
  }
  integrate_tracks(model, options, forward);
  for (std::size_t j = 0; j < drafts.size(); ++j) {
    if (!forward[j].error.empty()) batch.errors[j] = "PROTECTED: " + forward[j].error;
  }

  // Backward: each debris from its collision state, through -tc (the epoch, in its own time).
  std::vector<Track> backward;
  std::vector<std::pair<std::size_t, std::size_t>> owner;  // (scenario, debris) of each track
  for (std::size_t j = 0; j < drafts.size(); ++j) {
    const Draft& d = drafts[j];
    for (std::size_t i = 0; i < order_of[j].size() && batch.errors[j].empty(); ++i) {
      const std::size_t k = order_of[j][i];
      Track t;
      try {
        t.start = debris_at_collision(d, master_seed, static_cast<int>(k), forward[j].states[i]);
      } catch (const std::runtime_error& e) {
        batch.errors[j] = "DEBRIS" + std::to_string(k) + ": " + e.what();
        break;
      }
      t.times_s = {-d.planted[k].tc_s};
      backward.push_back(std::move(t));
      owner.emplace_back(j, k);
    }
  }
  options.detect_surface_impact = drafts.front().scenario.surface_impacts;
  integrate_tracks(model, options, backward);

  std::vector<std::vector<CartesianState>> debris_at_epoch(drafts.size());
  for (std::size_t j = 0; j < drafts.size(); ++j) debris_at_epoch[j].resize(drafts[j].planted.size());
  for (std::size_t t = 0; t < backward.size(); ++t) {
    const auto [j, k] = owner[t];
    if (!backward[t].error.empty() && batch.errors[j].empty()) {
      batch.errors[j] = "DEBRIS" + std::to_string(k) + " (carried back from its collision time " +
                        format_double(drafts[j].planted[k].tc_s) +
                        " s; t counts from there): " + backward[t].error;
    }
    if (backward[t].error.empty()) debris_at_epoch[j][k] = backward[t].states.front();
  }
  batch.scenarios.reserve(drafts.size());
  for (std::size_t j = 0; j < drafts.size(); ++j) {
    Draft& d = drafts[j];
    Scenario& s = d.scenario;
    for (std::size_t k = 0; k < d.planted.size(); ++k) {
      const PlantedDebris& p = d.planted[k];
      s.objects.push_back(
          {"DEBRIS" + std::to_string(k), debris_at_epoch[j][k], p.radius_m, 0.0, {}, 0.0, p.tc_s});
    }
    s.source.kind = "generated";
    s.source.generator = kGeneratorName;
    s.source.seed = master_seed;
    s.source.index = d.index;
    s.source.parameters = d.options.numeric_parameters();
    batch.scenarios.push_back(std::move(s));
  }
  return batch;
}

// Scenario `index` of a batch that starts at `first_index`, or the error that kept it from being made.
Scenario take(Batch& batch, std::int64_t first_index, std::int64_t index) {
  const auto j = static_cast<std::size_t>(index - first_index);
  if (!batch.errors[j].empty()) {
    throw std::runtime_error("generator: scenario " + std::to_string(index) + " " + batch.errors[j]);
  }
  return std::move(batch.scenarios[j]);
}

void check_options(const GeneratorOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("generator: " + why);
}

}  // namespace

Scenario generate_scenario(const GeneratorOptions& options, std::uint64_t master_seed, std::int64_t index) {
  if (index < 0) throw std::invalid_argument("generator: scenario index must not be negative");
  check_options(options);
  const std::int64_t first = index - index % kBatchSize;
  Batch batch = generate_batch(options, master_seed, first);
  return take(batch, first, index);
}

std::vector<Scenario> generate_bank(const GeneratorOptions& options, std::uint64_t master_seed,
                                    std::int64_t count, int threads) {
  check_options(options);
  const std::int64_t n = std::max<std::int64_t>(count, 0);
  std::vector<Batch> batches(static_cast<std::size_t>((n + kBatchSize - 1) / kBatchSize));
  parallel_for(batches.size(), threads, [&](std::size_t b) {
    batches[b] = generate_batch(options, master_seed, static_cast<std::int64_t>(b) * kBatchSize);
  });
  std::vector<Scenario> bank;
  bank.reserve(static_cast<std::size_t>(n));
  for (std::int64_t index = 0; index < n; ++index) {
    const std::int64_t first = index - index % kBatchSize;
    bank.push_back(take(batches[static_cast<std::size_t>(first / kBatchSize)], first, index));
  }
  return bank;
}

}  // namespace cambench
