// The environment for Python: one episode at a time (_Env, wrapped by cambench.CamEnv) and n of them
// stepped together on C++ threads (_VectorEnv, the C++ EnvironmentBatch, wrapped by cambench.VectorEnv).
// Observations are the learning features of design §9 with the predictions they are made from; see
// docs/python.md for what ends an episode.
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "bindings.h"
#include "cambench/policies/environment_batch.h"
#include "cambench/policies/episode.h"
#include "cambench/policies/policy.h"

namespace cambench::python {

namespace {

// The features, with the predictions they are made from (the exact ones, or with `features=fast` the
// linearised ones: observation_for fills them either way for the info's predicted Pc).
constexpr ObservationNeeds kFeatures{false, true, false};

// Held while a method works on an environment with the GIL released: a second Python thread calling
// into the same environment meanwhile gets an error rather than a data race.
class Exclusive {
 public:
  explicit Exclusive(std::atomic<bool>& busy) : busy_(busy) {
    if (busy_.exchange(true))
      throw std::runtime_error("the environment is in use by another thread (give each thread its own)");
  }
  ~Exclusive() { busy_ = false; }
  Exclusive(const Exclusive&) = delete;
  Exclusive& operator=(const Exclusive&) = delete;

 private:
  std::atomic<bool>& busy_;
};

// (low, high) of the features over a bank's episodes (its shortest window bounds the elapsed fraction).
py::tuple bounds_tuple(const Environment& environment, const std::vector<Scenario>& bank) {
  double shortest = std::numeric_limits<double>::infinity();
  for (const Scenario& s : bank) shortest = std::min(shortest, s.duration_s);
  const Environment::FeatureBounds b = environment.feature_bounds(shortest);
  return py::make_tuple(to_array(b.low), to_array(b.high));
}

// The largest Pc predicted ahead, for the info.
double predicted_pc_max(const Observation& o) {
  double m = 0.0;
  for (const PredictedConjunction& c : o.predictions) m = std::max(m, c.found ? c.pc : 0.0);
  return m;
}

// One environment with the bank it draws from, its observation kept with predictions and features.
class Episode {
 public:
  Episode(Bank bank, const EnvironmentOptions& options) : bank_(std::move(bank)), env_(options) {
    if (bank_.scenarios->empty()) throw py::value_error(bank_.name + ": the bank holds no scenario");
  }

  // Without the GIL.
  void reset(std::size_t scenario, std::uint64_t noise_seed) {
    started_ = false;
    scenario_ = scenario;
    env_.reset((*bank_.scenarios)[scenario], noise_seed);
    observe();
    started_ = true;
  }
  StepResult step(const Action& action) {
    const double before = env_.observation().time_s;
    last_ = env_.step(action);
    observe();
    step_s_ = observation_.time_s - before;
    return last_;
  }

  bool started() const { return started_; }
  bool done() const { return env_.done(); }
  std::atomic<bool> busy{false};
  std::size_t scenario() const { return scenario_; }
  double step_s() const { return step_s_; }
  const StepResult& last() const { return last_; }
  const Observation& observation() const { return observation_; }
  const Environment& environment() const { return env_; }
  const Bank& bank() const { return bank_; }

 private:
  // Features are always asked for, so observation_for fills observation_ itself.
  void observe() { observation_for(kFeatures, env_, &observation_); }

  Bank bank_;
  Environment env_;
  Observation observation_;
  StepResult last_;
  double step_s_ = 0.0;
  std::size_t scenario_ = 0;
  bool started_ = false;
};

py::dict outcome_dict(const EpisodeOutcome& out) {
  const auto v = [&](RewardComponent c) { return out.values[static_cast<std::size_t>(c)]; };
  py::dict d;
  d["return"] = out.reward.total;
  d["pc_total"] = out.pc_total;
  d["collision"] = out.collision;
  d["min_miss_m"] =
      std::isnan(out.min_miss_m) ? py::object(py::none()) : py::object(py::float_(out.min_miss_m));
  d["dv_mps"] = out.dv_mps;
  d["n_burns"] = out.n_burns;
  d["n_decisions"] = out.n_decisions;
  d["infeasible_actions"] = out.infeasible_actions;
  d["da_m"] = v(RewardComponent::kA);
  d["de"] = v(RewardComponent::kE);
  d["di_rad"] = v(RewardComponent::kI);
  d["draan_rad"] = v(RewardComponent::kRaan);
  d["dargp_rad"] = v(RewardComponent::kArgp);
  d["thresholds_met"] = out.reward.thresholds_met;
  py::dict components;
  for (int k = 0; k < kRewardComponentCount; ++k)
    components[py::str(std::string(component_name(static_cast<RewardComponent>(k))))] =
        out.reward.components[k];
  d["reward_components"] = components;
  d["n_conjunctions"] = out.conjunctions.size();
  return d;
}

py::dict step_info(const Episode& e) {
  const Observation& o = e.observation();
  py::dict d;
  d["scenario_id"] = (*e.bank().scenarios)[e.scenario()].id;
  d["time_s"] = o.time_s;
  d["decision"] = o.decision;
  d["step_s"] = e.step_s();
  d["burned"] = e.last().burned;
  d["infeasible"] = e.last().infeasible;
  d["fuel_left_mps"] = o.fuel_left_mps;
  // One entry per feature slot, in the slots' order (so that the shapes do not change between
  // scenarios and Gymnasium's vector environments can stack them): the Pc of the slot's encounter
  // and its debris' index, 0 and -1 for an empty slot. The per-debris lists: observation().
  const auto slots = static_cast<std::size_t>(e.environment().options().feature_slots);
  const std::vector<PredictedConjunction> ranked = most_dangerous_first(o.predictions);
  std::vector<double> pc(slots, 0.0);
  py::array_t<long long> debris(static_cast<py::ssize_t>(slots));
  for (std::size_t k = 0; k < slots; ++k) {
    const bool present = k < ranked.size() && ranked[k].found;
    pc[k] = present ? ranked[k].pc : 0.0;
    debris.mutable_data()[k] = present ? ranked[k].debris : -1;
  }
  d["predicted_pc"] = to_array(pc);
  d["predicted_debris"] = debris;
  d["predicted_pc_max"] = predicted_pc_max(o);
  if (e.done()) d["outcome"] = outcome_dict(e.environment().outcome());
  return d;
}

// cambench.VectorEnv's engine: the C++ EnvironmentBatch, with numpy arrays in and out and the GIL
// released while it steps.
class VectorEpisodes {
 public:
  VectorEpisodes(const Bank& bank, const EnvironmentOptions& options, int n, int threads, bool index_actions,
                 bool same_step)
      : index_actions_(index_actions),
        batch_(bank.scenarios, options, batch_options(n, threads, same_step)) {}

  std::size_t size() const { return static_cast<std::size_t>(batch_.size()); }
  int feature_count() const { return batch_.feature_count(); }
  py::tuple feature_bounds() const { return bounds_tuple(batch_.environment(0), batch_.bank()); }

  // One seed for all, or one for each environment.
  py::tuple reset(const std::vector<std::uint64_t>& seeds) {
    const Exclusive exclusive(busy_);
    {
      py::gil_scoped_release unlocked;
      if (seeds.size() == 1)
        batch_.reset(seeds.front());
      else
        batch_.reset(seeds);
    }
    started_ = true;
    return py::make_tuple(observations(), infos());
  }

  // The streams later automatic starts draw from, without starting anything.
  void seed(const std::vector<std::uint64_t>& seeds) {
    const Exclusive exclusive(busy_);
    batch_.seed(seeds);
  }

  // Environment k plays scenario scenarios[k] with noise seed noise_seeds[k].
  py::tuple start(const std::vector<std::size_t>& scenarios, const std::vector<std::uint64_t>& noise_seeds) {
    const Exclusive exclusive(busy_);
    if (scenarios.size() != size() || noise_seeds.size() != size())
      throw py::value_error("reset options: one scenario and one noise seed per environment (" +
                            std::to_string(size()) + ")");
    std::vector<EpisodeStart> starts;
    for (std::size_t k = 0; k < size(); ++k) starts.push_back({scenarios[k], noise_seeds[k]});
    {
      py::gil_scoped_release unlocked;
      batch_.start(starts);
    }
    started_ = true;
    return py::make_tuple(observations(), infos());
  }

  Observation observation(int k) const {
    if (!started_) throw py::value_error("observation() before reset()");
    return batch_.observation(k);
  }

  // Autoreset as the batch was made: Gymnasium's next step (a sub-environment that ended at the previous
  // step is reset now, its action ignored) or SB3's same step (it ends and starts in one step).
  py::tuple step(const py::handle& actions) {
    const Exclusive exclusive(busy_);
    if (!started_) throw py::value_error("step() before reset(): call reset() first");
    const std::vector<Action> a = parse_actions(actions);
    {
      py::gil_scoped_release unlocked;
      batch_.step(a);
    }
    const auto n = static_cast<py::ssize_t>(size());
    py::array_t<double> r(n, batch_.rewards().data());
    py::array_t<bool> term(n), trunc(n);
    for (py::ssize_t k = 0; k < n; ++k) {
      term.mutable_data()[k] = batch_.ended()[static_cast<std::size_t>(k)] != 0;
      trunc.mutable_data()[k] = false;
    }
    py::dict info = infos();
    if (batch_.options().autoreset == EnvironmentBatchOptions::Autoreset::kSameStep) {
      // The features each ended episode ended with (rows of the others are zeros).
      py::array_t<double> terminal({n, static_cast<py::ssize_t>(feature_count())});
      std::ranges::copy(batch_.terminal_features(), terminal.mutable_data());
      info["terminal_observation"] = terminal;
    }
    return py::make_tuple(observations(), r, term, trunc, info);
  }

 private:
  static EnvironmentBatchOptions batch_options(int n, int threads, bool same_step) {
    EnvironmentBatchOptions o;
    o.size = n;
    o.threads = threads;
    o.autoreset = same_step ? EnvironmentBatchOptions::Autoreset::kSameStep
                            : EnvironmentBatchOptions::Autoreset::kNextStep;
    return o;
  }

  std::vector<Action> parse_actions(const py::handle& actions) const {
    const py::array arr = py::array::ensure(actions);
    if (!arr) throw py::type_error("actions: an array is expected");
    const auto n = static_cast<py::ssize_t>(size());
    std::vector<Action> out(size());
    if (index_actions_) {
      const char kind = arr.dtype().kind();
      if (kind != 'i' && kind != 'u')
        throw py::type_error("actions: integer indices are expected (one per environment)");
      if (arr.ndim() != 1 || arr.shape(0) != n)
        throw py::value_error("actions: shape (" + std::to_string(n) + ",) is expected");
      const auto idx = py::array_t<long long, py::array::forcecast>::ensure(arr);
      for (py::ssize_t k = 0; k < n; ++k) {
        const long long i = idx.at(k);
        if (i < 0 || i >= kDiscreteActionCount)
          throw py::value_error("actions[" + std::to_string(k) + "]: " + std::to_string(i) +
                                " is outside [0, 625)");
        out[k] = discrete_action(static_cast<int>(i));
      }
      return out;
    }
    const auto v = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(arr);
    if (!v || v.ndim() != 2 || v.shape(0) != n || v.shape(1) != 4)
      throw py::value_error("actions: shape (" + std::to_string(n) +
                            ", 4) is expected (dv_R, dv_T, dv_N, wait)");
    for (py::ssize_t k = 0; k < n; ++k) {
      for (int j = 0; j < 4; ++j)
        if (!std::isfinite(v.at(k, j)))
          throw py::value_error("actions[" + std::to_string(k) + "] is not finite");
      out[k].dv_mps = Vec3(v.at(k, 0), v.at(k, 1), v.at(k, 2));
      out[k].wait_s = v.at(k, 3);
    }
    return out;
  }

  py::array_t<double> observations() const {
    const auto f = static_cast<py::ssize_t>(feature_count());
    py::array_t<double> obs({static_cast<py::ssize_t>(size()), f});
    std::ranges::copy(batch_.features(), obs.mutable_data());
    return obs;
  }

  // Gymnasium's vector info: arrays over the sub-environments, and for what only some have (an
  // episode's outcome), a boolean mask under the same key with a leading underscore.
  py::dict infos() const {
    const auto n = static_cast<py::ssize_t>(size());
    py::array_t<double> time(n), fuel(n), pc(n), ret(n), pc_total(n), dv(n);
    py::array_t<bool> burned(n), collision(n), met(n), has_outcome(n), was_reset(n);
    py::array_t<long long> scenario(n);
    for (py::ssize_t k = 0; k < n; ++k) {
      const int i = static_cast<int>(k);
      const Observation& o = batch_.observation(i);
      const bool end = batch_.ended()[static_cast<std::size_t>(k)] != 0;
      time.mutable_data()[k] = o.time_s;
      fuel.mutable_data()[k] = o.fuel_left_mps;
      pc.mutable_data()[k] = predicted_pc_max(o);
      burned.mutable_data()[k] = batch_.last_step(i).burned;
      scenario.mutable_data()[k] = static_cast<long long>(batch_.scenario_index(i));
      was_reset.mutable_data()[k] = batch_.started()[static_cast<std::size_t>(k)] != 0;
      has_outcome.mutable_data()[k] = end;
      ret.mutable_data()[k] = end ? batch_.outcome(i).reward.total : 0.0;
      pc_total.mutable_data()[k] = end ? batch_.outcome(i).pc_total : 0.0;
      dv.mutable_data()[k] = end ? batch_.outcome(i).dv_mps : 0.0;
      collision.mutable_data()[k] = end && batch_.outcome(i).collision;
      met.mutable_data()[k] = end && batch_.outcome(i).reward.thresholds_met;
    }
    py::dict d;
    d["time_s"] = time;
    d["fuel_left_mps"] = fuel;
    d["predicted_pc_max"] = pc;
    d["burned"] = burned;
    d["scenario_index"] = scenario;
    d["reset"] = was_reset;
    d["outcome_return"] = ret;
    d["outcome_pc_total"] = pc_total;
    d["outcome_dv_mps"] = dv;
    d["outcome_collision"] = collision;
    d["outcome_thresholds_met"] = met;
    for (const char* key : {"outcome_return", "outcome_pc_total", "outcome_dv_mps", "outcome_collision",
                            "outcome_thresholds_met"})
      d[py::str(std::string("_") + key)] = has_outcome;
    return d;
  }

  bool index_actions_;
  EnvironmentBatch batch_;
  bool started_ = false;
  std::atomic<bool> busy_{false};
};

}  // namespace

void bind_observations(py::module_& m) {
  py::class_<PredictedConjunction>(m, "PredictedConjunction",
                                   "The closest approach ahead of one debris, predicted from the observation")
      .def_readonly("debris", &PredictedConjunction::debris)
      .def_readonly("found", &PredictedConjunction::found)
      .def_readonly("tca_s", &PredictedConjunction::tca_s)
      .def_readonly("miss_m", &PredictedConjunction::miss_m)
      .def_readonly("pc", &PredictedConjunction::pc)
      .def_readonly("hbr_m", &PredictedConjunction::hbr_m)
      .def_property_readonly(
          "pc_status", [](const PredictedConjunction& c) { return std::string(to_string(c.pc_status)); })
      .def_property_readonly("miss_rtn_m",
                             [](const PredictedConjunction& c) { return to_array(c.miss_rtn_m); })
      .def_property_readonly(
          "relative_velocity_rtn_mps",
          [](const PredictedConjunction& c) { return to_array(c.relative_velocity_rtn_mps); })
      .def_property_readonly(
          "encounter_plane",
          [](const PredictedConjunction& c) -> py::object {
            if (!c.found) return py::none();
            Encounter e;
            try {
              e = encounter_from_states(c.protected_at_tca, c.cov_protected_m2, c.debris_at_tca,
                                        c.cov_debris_m2, c.hbr_m);
            } catch (const std::invalid_argument&) {
              return py::none();  // objects moving together: no plane normal to a relative velocity
            }
            py::dict plane;
            plane["x_m"] = e.plane.miss_x_m;
            plane["y_m"] = e.plane.miss_y_m;
            plane["cov_xx_m2"] = e.plane.cov_xx_m2;
            plane["cov_xy_m2"] = e.plane.cov_xy_m2;
            plane["cov_yy_m2"] = e.plane.cov_yy_m2;
            plane["hbr_m"] = e.plane.hbr_m;
            return plane;
          },
          "The encounter plane of the predicted closest approach from its states and reported "
          "covariances (x along the miss; combined position covariance, m^2), or None when no approach "
          "was found or the objects move together");

  py::class_<Observation>(m, "Observation", "What a policy sees at a decision (a copy; read-only)")
      .def_readonly("time_s", &Observation::time_s)
      .def_readonly("end_s", &Observation::end_s)
      .def_readonly("decision", &Observation::decision)
      .def_readonly("fuel_left_mps", &Observation::fuel_left_mps)
      .def_readonly("fuel_budget_mps", &Observation::fuel_budget_mps)
      .def_property_readonly("n_debris", [](const Observation& o) { return o.debris.size(); })
      .def_property_readonly("protected_state",
                             [](const Observation& o) { return to_array(o.protected_object.state); })
      .def_property_readonly("protected_covariance",
                             [](const Observation& o) {
                               py::array_t<double> a({6, 6});
                               Eigen::Map<Eigen::Matrix<double, 6, 6, Eigen::RowMajor>>(a.mutable_data()) =
                                   o.protected_object.covariance;
                               return a;
                             })
      .def_property_readonly("protected_radius_m",
                             [](const Observation& o) { return o.protected_object.radius_m; })
      .def_property_readonly("debris_states",
                             [](const Observation& o) {
                               std::vector<CartesianState> states;
                               for (const ObservedObject& d : o.debris) states.push_back(d.state);
                               return to_array(states);
                             })
      .def_property_readonly("debris_covariances",
                             [](const Observation& o) {
                               std::vector<Mat6> covariances;
                               for (const ObservedObject& d : o.debris) covariances.push_back(d.covariance);
                               return to_array(covariances);
                             })
      .def_property_readonly("debris_radius_m",
                             [](const Observation& o) {
                               std::vector<double> r;
                               for (const ObservedObject& d : o.debris) r.push_back(d.radius_m);
                               return to_array(r);
                             })
      .def_property_readonly("hbr_m", [](const Observation& o) { return to_array(o.hbr_m); })
      .def_property_readonly(
          "known_values",
          [](const Observation& o) {
            py::dict d;
            for (int k = 1; k < kRewardComponentCount; ++k)
              d[py::str(std::string(component_name(static_cast<RewardComponent>(k))))] = o.known_values[k];
            return d;
          },
          "the element deviations and fuel used so far (reward components except pc)")
      .def_readonly("predictions", &Observation::predictions, "filled when the policy needs predictions")
      .def_property_readonly(
          "features", [](const Observation& o) { return to_array(o.features); },
          "filled when the policy needs features (design §9)")
      .def_property_readonly("truth", [](const Observation& o) -> py::object {
        if (!o.truth) return py::none();
        return to_array(*o.truth);
      });
}

namespace {

void bind_env(py::module_& m) {
  py::class_<Episode>(m, "_Env", "One environment (cambench.CamEnv wraps it)")
      .def(py::init([](Bank bank, const std::string& preset, const py::dict& env) {
             return std::make_unique<Episode>(std::move(bank), environment_from(preset, env));
           }),
           py::arg("bank"), py::arg("preset"), py::arg("env"))
      .def_property_readonly("feature_count",
                             [](const Episode& e) { return e.environment().feature_count(); })
      .def_property_readonly(
          "feature_bounds",
          [](const Episode& e) { return bounds_tuple(e.environment(), *e.bank().scenarios); },
          "(low, high): where every feature of the bank's episodes lies")
      .def_property_readonly("options",
                             [](const Episode& e) { return e.environment().options().key_values(); })
      .def_property_readonly("started", &Episode::started)
      .def_property_readonly("done", &Episode::done)
      .def_property_readonly("scenario_index", &Episode::scenario)
      .def(
          "reset",
          [](Episode& e, std::size_t scenario, std::uint64_t noise_seed) {
            if (scenario >= e.bank().scenarios->size()) throw py::index_error("scenario index out of range");
            const Exclusive exclusive(e.busy);
            {
              py::gil_scoped_release unlocked;
              e.reset(scenario, noise_seed);
            }
            return py::make_tuple(to_array(e.observation().features), step_info(e));
          },
          py::arg("scenario"), py::arg("noise_seed"))
      .def(
          "step",
          [](Episode& e, const py::handle& action, bool allow_index, bool allow_vector) {
            const Exclusive exclusive(e.busy);
            if (!e.started()) throw py::value_error("step() before reset(): call reset() first");
            if (e.done())
              throw py::value_error("step() after the episode ended (terminated): call reset() first");
            const Action a = action_from(action, allow_index, allow_vector);
            StepResult r;
            {
              py::gil_scoped_release unlocked;
              r = e.step(a);
            }
            return py::make_tuple(to_array(e.observation().features), r.reward, r.done, false, step_info(e));
          },
          py::arg("action"), py::arg("allow_index"), py::arg("allow_vector"))
      .def(
          "_time_steps",
          [](const Episode& e, std::size_t scenario, std::uint64_t noise_seed,
             const std::vector<int>& actions) {
            // The steps CamEnv.step makes, made in C++ by a twin environment (for bench/python).
            Episode twin(e.bank(), e.environment().options());
            std::vector<Action> a;
            for (int k : actions) a.push_back(discrete_action(k));
            py::gil_scoped_release unlocked;
            twin.reset(scenario, noise_seed);
            const auto start = std::chrono::steady_clock::now();
            std::size_t k = 0;
            for (; k < a.size() && !twin.done(); ++k) twin.step(a[k]);
            const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            return std::make_pair(s, k);
          },
          py::arg("scenario"), py::arg("noise_seed"), py::arg("actions"))
      .def(
          "observation", [](const Episode& e) { return e.observation(); },
          "the current observation with predictions and features (a copy)")
      .def("outcome", [](const Episode& e) {
        if (!e.started() || !e.done()) throw py::value_error("outcome() before the episode ended");
        return outcome_dict(e.environment().outcome());
      });
}

void bind_vector_env(py::module_& m) {
  py::class_<VectorEpisodes>(m, "_VectorEnv", "n environments stepped on C++ threads (cambench.VectorEnv)")
      .def(py::init([](Bank bank, const std::string& preset, const py::dict& env, int n, int threads,
                       bool index_actions, bool same_step) {
             if (n < 1 || n > 4096) throw py::value_error("n must be in 1..4096");
             if (threads < 1 || threads > 256) throw py::value_error("threads must be in 1..256");
             return std::make_unique<VectorEpisodes>(bank, environment_from(preset, env), n, threads,
                                                     index_actions, same_step);
           }),
           py::arg("bank"), py::arg("preset"), py::arg("env"), py::arg("n"), py::arg("threads"),
           py::arg("index_actions"), py::arg("same_step") = false)
      .def_property_readonly("feature_count", &VectorEpisodes::feature_count)
      .def_property_readonly("feature_bounds", &VectorEpisodes::feature_bounds)
      .def("__len__", &VectorEpisodes::size)
      .def("reset", &VectorEpisodes::reset, py::arg("seeds"))
      .def("seed", &VectorEpisodes::seed, py::arg("seeds"))
      .def("start", &VectorEpisodes::start, py::arg("scenarios"), py::arg("noise_seeds"))
      .def("observation", &VectorEpisodes::observation, py::arg("index"))
      .def("step", &VectorEpisodes::step, py::arg("actions"));
}

}  // namespace

void bind_environments(py::module_& m) {
  bind_env(m);
  bind_vector_env(m);
}

}  // namespace cambench::python
