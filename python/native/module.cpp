// The extension module cambench._native: the C++ library for Python (docs/python.md). The GIL is
// released whenever C++ works (propagation, generation, runs) and taken back only to call Python.
#include <pybind11/stl.h>

#include <cmath>

#include "bindings.h"
#include "cambench/astro/frames.h"
#include "cambench/astro/propagator.h"
#include "cambench/astro/sgp4.h"
#include "cambench/astro/tle.h"
#include "cambench/cli/main.h"
#include "cambench/policies/episode.h"
#include "cambench/policies/plugin.h"
#include "cambench/runner/common.h"
#include "cambench/runner/runner.h"
#include "cambench/scenarios/cdm.h"
#include "cambench/scenarios/scenario.h"
#include "cambench/scenarios/space_navigator.h"

namespace cambench::python {

std::optional<long long> integer_of(const py::handle& value) {
  if (py::isinstance<py::bool_>(value) || PyBool_Check(value.ptr()) || !PyIndex_Check(value.ptr()))
    return std::nullopt;
  if (py::isinstance(value, py::module_::import("numpy").attr("bool_"))) return std::nullopt;
  PyObject* index = PyNumber_Index(value.ptr());
  if (!index) {  // __index__ refused (a float array, say): not an integer
    PyErr_Clear();
    return std::nullopt;
  }
  const auto number = py::reinterpret_steal<py::int_>(index);
  int overflow = 0;
  const long long k = PyLong_AsLongLongAndOverflow(number.ptr(), &overflow);
  if (overflow != 0) throw py::value_error(py::repr(number).cast<std::string>() + " is out of range");
  return k;
}

std::vector<std::pair<std::string, std::string>> overrides_from(const py::dict& env) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& [k, v] : env) {
    if (!py::isinstance<py::str>(k))
      throw py::type_error("environment keys are strings, got " + py::repr(k).cast<std::string>());
    const std::string key = k.cast<std::string>();
    if (py::isinstance<py::bool_>(v)) {
      out.emplace_back(key, v.cast<bool>() ? "on" : "off");
    } else if (py::isinstance<py::str>(v)) {
      out.emplace_back(key, v.cast<std::string>());
    } else if (v.is_none()) {
      out.emplace_back(key, "none");
    } else if (const auto k = integer_of(v)) {
      out.emplace_back(key, std::to_string(*k));
    } else if (PyFloat_Check(v.ptr()) || py::isinstance(v, py::module_::import("numbers").attr("Real"))) {
      // repr: the shortest text that reads back as the same double.
      out.emplace_back(
          key, py::repr(py::reinterpret_steal<py::object>(PyNumber_Float(v.ptr()))).cast<std::string>());
    } else {
      throw py::type_error("'" + key + "': a str, number or bool is expected, got " +
                           py::repr(py::type::of(v)).cast<std::string>());
    }
  }
  return out;
}

EnvironmentOptions environment_from(const std::string& preset, const py::dict& env) {
  try {
    return environment_options(preset, overrides_from(env));
  } catch (const UsageError& e) {
    std::string what = e.what();
    if (what.rfind("--env: ", 0) == 0) what = "env: " + what.substr(7);
    if (what.rfind("--preset: ", 0) == 0) what = "preset: " + what.substr(10);
    throw py::value_error(what);
  }
}

py::array_t<double> to_array(const std::vector<double>& values) {
  return py::array_t<double>(static_cast<py::ssize_t>(values.size()), values.data());
}

py::array_t<double> to_array(const Vec3& vector) { return py::array_t<double>(3, vector.data()); }

py::array_t<double> to_array(const CartesianState& state) {
  py::array_t<double> a(6);
  Eigen::Map<Vec3>(a.mutable_data()) = state.position_m;
  Eigen::Map<Vec3>(a.mutable_data() + 3) = state.velocity_mps;
  return a;
}

py::array_t<double> to_array(const std::vector<CartesianState>& states) {
  py::array_t<double> a({static_cast<py::ssize_t>(states.size()), py::ssize_t{6}});
  for (std::size_t k = 0; k < states.size(); ++k) {
    Eigen::Map<Vec3>(a.mutable_data() + 6 * k) = states[k].position_m;
    Eigen::Map<Vec3>(a.mutable_data() + 6 * k + 3) = states[k].velocity_mps;
  }
  return a;
}

py::array_t<double> to_array(const std::vector<Mat6>& matrices) {
  py::array_t<double> a({static_cast<py::ssize_t>(matrices.size()), py::ssize_t{6}, py::ssize_t{6}});
  for (std::size_t k = 0; k < matrices.size(); ++k)
    Eigen::Map<Eigen::Matrix<double, 6, 6, Eigen::RowMajor>>(a.mutable_data() + 36 * k) = matrices[k];
  return a;
}

Action action_from(const py::handle& action, bool allow_index, bool allow_vector) {
  const std::string expected = allow_index && allow_vector
                                   ? "an int in [0, 625) or 4 numbers (dv_R, dv_T, dv_N [m/s], wait [s])"
                               : allow_index ? "an int in [0, 625) (the paper's grid)"
                                             : "4 numbers (dv_R, dv_T, dv_N [m/s], wait [s])";
  const bool is_array = py::isinstance<py::array>(action);
  const bool scalar = !is_array || py::reinterpret_borrow<py::array>(action).ndim() == 0;
  if (const auto index = scalar ? integer_of(action) : std::nullopt) {
    if (!allow_index) throw py::type_error("action: expected " + expected + ", got an integer");
    const long long k = *index;
    if (k < 0 || k >= kDiscreteActionCount)
      throw py::value_error("action: " + std::to_string(k) + " is outside [0, 625)");
    return discrete_action(static_cast<int>(k));
  }
  if (!allow_vector || py::isinstance<py::bool_>(action) || py::isinstance<py::str>(action) ||
      py::isinstance<py::bytes>(action) || (scalar && !py::isinstance<py::sequence>(action)))
    throw py::type_error("action: expected " + expected + ", got " +
                         py::repr(py::type::of(action)).cast<std::string>());
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(action);
  } catch (const py::error_already_set&) {
  }
  if (!a || a.ndim() != 1 || a.shape(0) != 4)
    throw py::value_error("action: expected " + expected + ", got " +
                          (a ? "shape " + py::str(py::tuple(py::cast(std::vector<py::ssize_t>(
                                                      a.shape(), a.shape() + a.ndim()))))
                                              .cast<std::string>()
                             : py::repr(action).cast<std::string>()));
  const double* p = a.data();
  for (int k = 0; k < 4; ++k)
    if (!std::isfinite(p[k]))
      throw py::value_error("action: component " + std::to_string(k) + " is not finite");
  Action out;
  out.dv_mps = Vec3(p[0], p[1], p[2]);
  out.wait_s = p[3];
  return out;
}

std::string python_error_text(const py::error_already_set& e) {
  std::string text = e.what();
  if (const auto at = text.find("\n\nAt:"); at != std::string::npos) text.resize(at);
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  return text;
}

namespace {

py::dict run_benchmark_from_python(RunOptions options) {
  bool interrupted = false;
  // Checked on this (the main) thread after each row: Ctrl-C stops the run with the rows so far kept.
  options.keep_going = [&interrupted] {
    py::gil_scoped_acquire locked;
    if (PyErr_CheckSignals() != 0) {
      PyErr_Clear();
      interrupted = true;
    }
    return !interrupted;
  };
  RunReport report;
  try {
    py::gil_scoped_release unlocked;
    report = run_benchmark(options);
  } catch (const RunInterrupted& e) {
    PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
    throw py::error_already_set();
  } catch (const UsageError& e) {
    throw py::value_error(e.what());
  }
  py::dict d;
  d["episodes"] = report.episodes;
  d["resumed"] = report.resumed;
  d["errors"] = report.errors;
  d["report"] = report.FullReport();
  return d;
}

// Every kind of error the library raises and the Python exception it becomes, in one table: what
// was given is wrong (a file, a scenario, a plug-in, an argument): ValueError; a computation failed:
// RuntimeError.
void register_errors(py::module_& m) {
  py::register_exception<BankError>(m, "BankError", PyExc_ValueError);
  py::register_exception<CdmError>(m, "CdmError", PyExc_ValueError);
  py::register_exception<SpaceNavigatorError>(m, "SpaceNavigatorError", PyExc_ValueError);
  py::register_exception<TleError>(m, "TleError", PyExc_ValueError);
  py::register_exception<InvalidScenario>(m, "ScenarioError", PyExc_ValueError);
  py::register_exception<PluginError>(m, "PluginError", PyExc_ValueError);
  py::register_exception<UsageError>(m, "UsageError", PyExc_ValueError);
  py::register_exception<PropagationError>(m, "PropagationError", PyExc_RuntimeError);
  py::register_exception<Sgp4Error>(m, "Sgp4Error", PyExc_RuntimeError);
}

// Frames, presets, environment keys and episode seeds.
void bind_environment_helpers(py::module_& m) {
  m.def(
      "rtn_to_inertial",
      [](const py::array_t<double, py::array::forcecast>& v,
         const py::array_t<double, py::array::forcecast>& state) {
        if (v.ndim() != 1 || v.shape(0) != 3 || state.ndim() != 1 || state.shape(0) != 6)
          throw py::value_error("rtn_to_inertial: a 3-vector and a 6-vector state are expected");
        const CartesianState x{Vec3(state.at(0), state.at(1), state.at(2)),
                               Vec3(state.at(3), state.at(4), state.at(5))};
        const Vec3 r = rtn_to_inertial(Vec3(v.at(0), v.at(1), v.at(2)), x);
        return to_array(std::vector<double>(r.data(), r.data() + 3));
      },
      py::arg("vector_rtn"), py::arg("state"), "a vector in the RTN frame of `state` in inertial axes");
  m.def("presets", &EnvironmentOptions::preset_names, "the environment presets");
  m.def("environment_keys", &EnvironmentOptions::keys, "the keys env={...} may set");
  m.def(
      "environment_options",
      [](const std::string& preset, const py::dict& env) {
        return environment_from(preset, env).key_values();
      },
      py::arg("preset") = "paper", py::arg("env") = py::dict(),
      "every environment key with its value for a preset and overrides, as `cambench run` records them");
  m.def(
      "episode_seeds",
      [](const std::string& scenario_id, std::uint64_t seed) {
        const EpisodeSeeds s = EpisodeSeeds::for_scenario(scenario_id, seed);
        return std::make_pair(s.noise, s.policy);
      },
      py::arg("scenario_id"), py::arg("seed"),
      "(noise seed, policy seed) of a benchmark's episode (scenario, seed): the same noise `cambench run "
      "--seeds` shows");
}

// The build, cambench.run's runner and the command line.
void bind_runs(py::module_& m) {
  m.def(
      "build_info",
      [] {
        const BuildInfo b = cli::this_build();
        py::dict d;
        d["version"] = b.version;
        d["commit"] = b.commit;
        d["compiler"] = b.compiler;
        d["build_type"] = b.build_type;
        d["flags"] = b.flags;
        return d;
      },
      "how this module was built");
  m.def(
      "_run",
      [](const std::string& bank_path, std::optional<std::string> bank_text,
         std::vector<std::string> policies, std::uint64_t first_seed, std::uint64_t last_seed,
         const std::string& out, const std::string& preset, const py::dict& env, int threads, bool timings,
         bool progress, std::vector<std::string> plugins, PolicyRegistry* registry,
         const std::string& command_line) {
        RunOptions o;
        o.preset = preset;
        o.environment = overrides_from(env);
        o.threads = threads;
        o.timings = timings;
        o.progress = progress;
        o.command_line = command_line;
        o.build = cli::this_build();
        o.bank_path = bank_path;
        o.bank_text = std::move(bank_text);
        o.policies = std::move(policies);
        o.plugins = std::move(plugins);
        o.first_seed = first_seed;
        o.last_seed = last_seed;
        o.out_dir = out;
        o.registry = registry;
        return run_benchmark_from_python(std::move(o));
      },
      py::arg("bank_path"), py::arg("bank_text"), py::arg("policies"), py::arg("first_seed"),
      py::arg("last_seed"), py::arg("out"), py::arg("preset"), py::arg("env"), py::arg("threads"),
      py::arg("timings"), py::arg("progress"), py::arg("plugins"), py::arg("registry"),
      py::arg("command_line"));
  m.def(
      "_cli_main",
      [](std::vector<std::string> args) {
        std::vector<char*> argv;
        for (std::string& a : args) argv.push_back(a.data());
        argv.push_back(nullptr);
        py::gil_scoped_release unlocked;
        return cli::main_with_args(static_cast<int>(args.size()), argv.data());
      },
      py::arg("argv"), "the cambench command line in this process (python3 -m cambench ...)");
}

}  // namespace

}  // namespace cambench::python

PYBIND11_MODULE(_native, m) {
  using namespace cambench;
  using namespace cambench::python;
  m.doc() = "cambench's C++ library (the environment, banks, policies and runner) for Python";

  register_errors(m);
  bind_banks(m);
  bind_observations(m);
  bind_environments(m);
  bind_policies(m);
  bind_environment_helpers(m);
  bind_runs(m);
}
