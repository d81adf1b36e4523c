#include "cambench/scenarios/generator.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "cambench/core/constants.h"
#include "cambench/core/format.h"
#include "cambench/core/kepler.h"
#include "cambench/core/parallel.h"
#include "cambench/core/propagator.h"
#include "cambench/core/random.h"
#include "cambench/core/spec_string.h"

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

// Purposes of the derived streams.
constexpr std::uint64_t kStreamScenario = 0;
constexpr std::uint64_t kStreamRandomised = 1;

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
  throw std::invalid_argument("unknown generator parameter '" + name +
                              "' (valid: " + join_names(parameter_names()) + ")");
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

Scenario generate_scenario(const GeneratorOptions& base, std::uint64_t master_seed, std::int64_t index) {
  std::string why;
  if (!base.IsValid(&why)) throw std::invalid_argument("generator: " + why);
  GeneratorOptions o = base;
  if (o.randomised == 1.0) {
    Random meta(derive_seed(master_seed, static_cast<std::uint64_t>(index), kStreamRandomised));
    o.n_debris = 1.0 + std::floor(5.0 * meta.uniform());
    o.window_days = uniform(meta, 0.5, 2.0);
    o.pos_sigma_m = uniform(meta, 0.0, 3000.0);
    o.vel_ratio_sigma = uniform(meta, 0.0, 0.1);
    o.i_t_rad = uniform(meta, 0.2, 0.8);
  }
  Random rng(derive_seed(master_seed, static_cast<std::uint64_t>(index), kStreamScenario));
  const Constants& constants = constants_by_name("egm96");
  const double mu = constants.mu_m3ps2;
  const ForceModel model = ForceModel::parse(o.force_model, constants);
  const double window_s = o.window_days * 86400.0;

  Scenario s;
  s.id = "gen-" + std::to_string(master_seed) + "-" + std::to_string(index);
  s.epoch_mjd2000 = o.epoch_mjd2000;
  s.duration_s = window_s;
  s.force_model = model.spec();
  s.constants = constants.name;
  s.mu_m3ps2 = mu;
  s.surface_impacts = o.surface_impacts == 1.0;
  const KeplerianElements el{uniform(rng, o.a_min_m, o.a_max_m), uniform(rng, 0.0, o.e_max),
                             uniform(rng, 0.0, kTwoPi),          uniform(rng, 0.0, kTwoPi),
                             uniform(rng, 0.0, kTwoPi),          uniform(rng, 0.0, kTwoPi)};
  ScenarioObject protected_object{
      "PROTECTED", elements_to_state(el, mu), uniform(rng, o.radius_min_m, o.radius_max_m), o.fuel_mps, {}, 0.0, {}};

  // All random numbers of the debris first, in index order, so that they do not depend on the
  // propagation; then the protected object forward through the collision times.
  struct Planted {
    double tc_s;
    Vec3 offset_m;
    double theta_rad, speed_ratio, radius_m;
  };
  const int n = static_cast<int>(o.n_debris);
  std::vector<Planted> planted;
  planted.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    Planted p;
    p.tc_s = uniform(rng, 0.0, window_s);
    p.offset_m = Vec3(rng.normal(), rng.normal(), rng.normal()) * o.pos_sigma_m;
    p.theta_rad = rng.uniform() < 0.5 ? uniform(rng, o.i_t_rad, kPi - o.i_t_rad)
                                      : uniform(rng, kPi + o.i_t_rad, kTwoPi - o.i_t_rad);
    p.speed_ratio = 1.0 + o.vel_ratio_sigma * rng.normal();
    p.radius_m = uniform(rng, o.debris_radius_min_m, o.debris_radius_max_m);
    planted.push_back(p);
  }
  // The protected object's states at the collision times, visited in time order.
  std::vector<std::size_t> order(planted.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return planted[a].tc_s < planted[b].tc_s; });
  std::vector<double> grid(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) grid[k] = planted[order[k]].tc_s;
  std::vector<CartesianState> protected_at_tc(planted.size());
  {
    Propagator forward(model, 0.0, {protected_object.state});
    std::size_t next = 0;
    forward.sample(
        grid, [&](double, const std::vector<CartesianState>& st) { protected_at_tc[order[next++]] = st[0]; });
  }

  s.objects.push_back(std::move(protected_object));
  for (int k = 0; k < n; ++k) {
    const Planted& p = planted[static_cast<std::size_t>(k)];
    const CartesianState& pc = protected_at_tc[static_cast<std::size_t>(k)];
    CartesianState debris;
    debris.position_m = pc.position_m + p.offset_m;
    // The protected velocity rotated by theta in the plane of v_p and w = r_debris x v_p.
    const Vec3 w = debris.position_m.cross(pc.velocity_mps).normalized();
    Vec3 v = std::cos(p.theta_rad) * pc.velocity_mps + pc.velocity_mps.norm() * std::sin(p.theta_rad) * w;
    double ratio = p.speed_ratio;
    if (s.surface_impacts) {
      // A solid Earth: redraw the speed ratio (from its own stream) until the orbit keeps its perigee
      // above the floor; the draw is then from the truncated normal.
      Random redraw(
          derive_seed(master_seed, static_cast<std::uint64_t>(index), 100 + static_cast<std::uint64_t>(k)));
      const auto perigee_clear = [&](const Vec3& velocity) {
        try {
          const KeplerianElements e = state_to_elements({debris.position_m, velocity}, mu);
          return e.a_m * (1.0 - e.e) > o.perigee_floor_m;
        } catch (const std::invalid_argument&) {
          return false;  // not a closed orbit
        }
      };
      for (int attempt = 0;; ++attempt) {
        if (perigee_clear(v * ratio)) break;
        if (attempt == 1000)
          throw std::runtime_error("generator: no debris orbit above the perigee floor in 1000 draws");
        ratio = 1.0 + o.vel_ratio_sigma * redraw.normal();
      }
    }
    debris.velocity_mps = v * ratio;
    PropagatorOptions options;
    options.detect_surface_impact = s.surface_impacts;
    Propagator back(model, p.tc_s, {debris}, options);
    back.propagate_to(0.0);
    s.objects.push_back({"DEBRIS" + std::to_string(k), back.state(0), p.radius_m, 0.0, {}, 0.0, p.tc_s});
  }
  s.source.kind = "generated";
  s.source.generator = kGeneratorName;
  s.source.seed = master_seed;
  s.source.index = index;
  s.source.parameters = o.numeric_parameters();
  return s;
}

std::vector<Scenario> generate_bank(const GeneratorOptions& options, std::uint64_t master_seed,
                                    std::int64_t count, int threads) {
  std::vector<Scenario> bank(static_cast<std::size_t>(std::max<std::int64_t>(count, 0)));
  parallel_for(bank.size(), threads, [&](std::size_t k) {
    bank[k] = generate_scenario(options, master_seed, static_cast<std::int64_t>(k));
  });
  return bank;
}

}  // namespace cambench
