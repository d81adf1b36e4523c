// Python policies in the C++ runner: a Python object with reset(info) and act(observation) seen as a
// cambench::Policy. Each call into Python takes the GIL, so that on N runner threads the
// propagation runs in parallel while Python code runs one call at a time (docs/python.md).
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <optional>

#include "bindings.h"
#include "cambench/base/random.h"
#include "cambench/base/spec_string.h"
#include "cambench/cli/main.h"
#include "cambench/policies/builtins.h"
#include "cambench/policies/conformance.h"
#include "cambench/policies/plugin.h"
#include "cambench/policies/registry.h"

namespace cambench::python {

namespace {

// What a Python policy is told before its first decision: the C++ EpisodeInfo with a copy of the
// environment's options in place of the pointers into the environment, so that a policy may keep it.
struct PythonEpisodeInfo : EpisodeInfo {
  explicit PythonEpisodeInfo(const EpisodeInfo& info) : EpisodeInfo(info) {
    if (info.environment) options = *info.environment;
    environment = options ? &*options : nullptr;
    predictor = nullptr;
  }
  PythonEpisodeInfo(const PythonEpisodeInfo& other)
      : PythonEpisodeInfo(static_cast<const EpisodeInfo&>(other)) {}
  PythonEpisodeInfo& operator=(const PythonEpisodeInfo&) = delete;
  std::optional<EnvironmentOptions> options;
};

// What a Python error says, for a row's message or a C++ exception.
std::string describe_python_error(const std::string& policy, py::error_already_set& e) {
  return "python policy '" + policy + "': " + python_error_text(e);
}

ObservationNeeds needs_of(const py::object& policy, const std::string& name) {
  ObservationNeeds needs;
  if (!py::hasattr(policy, "needs")) return needs;
  py::object n = policy.attr("needs");
  if (PyCallable_Check(n.ptr())) n = n();
  if (n.is_none()) return needs;
  if (py::isinstance<py::str>(n)) n = py::make_tuple(n);
  for (const py::handle item : n) {
    const std::string what = py::str(item).cast<std::string>();
    if (what == "predictions") {
      needs.predictions = true;
    } else if (what == "features") {
      needs.features = true;
    } else if (what == "truth") {
      needs.truth = true;
    } else {
      throw std::invalid_argument("python policy '" + name + "': needs: unknown '" + what +
                                  "' (valid: predictions, features, truth)");
    }
  }
  return needs;
}

class PythonPolicy final : public Policy {
 public:
  PythonPolicy(py::object policy, std::string name) : policy_(std::move(policy)), name_(std::move(name)) {
    for (const char* method : {"reset", "act"}) {
      if (!py::hasattr(policy_, method) || !PyCallable_Check(policy_.attr(method).ptr()))
        throw std::invalid_argument("python policy '" + name_ + "': has no method " + method +
                                    "() (a policy has reset(info) and act(observation))");
    }
    needs_ = needs_of(policy_, name_);
  }
  ~PythonPolicy() override {
    py::gil_scoped_acquire locked;
    policy_ = py::object();
  }
  ObservationNeeds needs() const override { return needs_; }
  void reset(const EpisodeInfo& info) override {
    py::gil_scoped_acquire locked;
    try {
      policy_.attr("reset")(PythonEpisodeInfo(info));
    } catch (py::error_already_set& e) {
      throw std::runtime_error(describe_python_error(name_, e));
    }
  }
  Action act(const Observation& observation) override {
    py::gil_scoped_acquire locked;
    try {
      const py::object answer = policy_.attr("act")(observation);
      return action_from(answer, true, true);
    } catch (py::error_already_set& e) {
      throw std::runtime_error(describe_python_error(name_, e));
    } catch (const py::builtin_exception& e) {  // what act returned is not an action
      throw std::runtime_error("python policy '" + name_ + "': act() returned a bad " + e.what());
    }
  }

 private:
  py::object policy_;
  std::string name_;
  ObservationNeeds needs_;
};

PolicyParameter::Type parameter_type(const std::string& type) {
  if (type == "number") return PolicyParameter::Type::kNumber;
  if (type == "integer") return PolicyParameter::Type::kInteger;
  if (type == "string") return PolicyParameter::Type::kString;
  if (type == "file") return PolicyParameter::Type::kFile;
  throw py::value_error("parameter type '" + type + "' is not one of number, integer, string, file");
}

// The registry Python's CLI loader returned: kept for the life of the process, as the runs use it.
py::object& cli_registry() {
  static py::object* r = new py::object();  // never destroyed: the interpreter may be gone at exit
  return *r;
}

// Registers a Python policy class: its factory called with the spec's parameters as keywords.
void add_python_policy(
    PolicyRegistry& r, const std::string& name, const std::string& doc,
    const std::vector<std::tuple<std::string, std::string, std::string, std::string>>& parameters,
    py::object factory, const std::string& details) {
  PolicyInfo info;
  info.name = name;
  info.doc = doc;
  for (const auto& [pname, type, default_value, pdoc] : parameters)
    info.parameters.push_back({pname, parameter_type(type), default_value, pdoc});
  // Released with the registry, which Python owns (so under the GIL).
  auto shared_factory = std::make_shared<py::object>(std::move(factory));
  const std::vector<PolicyParameter> params = info.parameters;
  info.make = [shared_factory, params, name](const PolicyConfig& c) -> std::unique_ptr<Policy> {
    py::gil_scoped_acquire locked;
    py::dict kwargs;
    for (const PolicyParameter& p : params) {
      const py::str key(p.name);
      switch (p.type) {
        case PolicyParameter::Type::kNumber:
          kwargs[key] = c.number(p.name);
          break;
        case PolicyParameter::Type::kInteger:
          kwargs[key] = c.integer(p.name);
          break;
        case PolicyParameter::Type::kString:
          kwargs[key] = c.string(p.name);
          break;
        case PolicyParameter::Type::kFile:
          kwargs[key] = c.file(p.name);
          break;
      }
    }
    try {
      return std::make_unique<PythonPolicy>((*shared_factory)(**kwargs), name);
    } catch (py::error_already_set& e) {
      throw std::invalid_argument(describe_python_error(name, e));
    }
  };
  if (!details.empty()) info.describe = [details](const PolicyConfig&) { return details; };
  r.add(std::move(info));
}

void bind_episode_info(py::module_& m) {
  py::class_<PythonEpisodeInfo>(m, "EpisodeInfo", "What a policy is told before its first decision")
      .def_readonly("scenario_id", &EpisodeInfo::scenario_id)
      .def_readonly("duration_s", &EpisodeInfo::duration_s)
      .def_readonly("n_debris", &EpisodeInfo::n_debris)
      .def_readonly("fuel_budget_mps", &EpisodeInfo::fuel_budget_mps)
      .def_readonly("seed", &EpisodeInfo::seed, "the policy's own random stream for this episode")
      .def_readonly("feature_count", &EpisodeInfo::feature_count)
      .def_property_readonly(
          "base_step_s", [](const PythonEpisodeInfo& i) { return i.options ? i.options->base_step_s : 0.0; })
      .def_property_readonly(
          "dv_frame",
          [](const PythonEpisodeInfo& i) -> std::string {
            if (!i.options) return "";
            return i.options->dv_frame == EnvironmentOptions::DvFrame::kRtn ? "rtn" : "inertial";
          },
          "rtn or inertial: the frame of an action's dv")
      .def_property_readonly(
          "preset", [](const PythonEpisodeInfo& i) { return i.options ? i.options->preset : std::string(); })
      .def("__repr__",
           [](const PythonEpisodeInfo& i) { return "<cambench.EpisodeInfo '" + i.scenario_id + "'>"; });
}

void bind_registry(py::module_& m) {
  py::class_<PolicyRegistry>(m, "Registry", "Policies by name: the built-in ones and those added here")
      .def(py::init([] { return PolicyRegistry(global_policy_registry()); }))
      .def("names", &PolicyRegistry::names)
      .def("__contains__",
           [](const PolicyRegistry& r, const std::string& name) { return r.find(name) != nullptr; })
      .def(
          "load_plugin",
          [](PolicyRegistry& r, const std::string& path) { load_plugin(path, r); },
          py::arg("path"))
      .def(
          "canonical",
          [](const PolicyRegistry& r, const std::string& spec) {
            return r.configure(spec).spec().to_string();
          },
          py::arg("spec"),
          "the spec as the runner writes it; ValueError listing the valid names or parameters")
      .def("_add_python", &add_python_policy, py::arg("name"), py::arg("doc"), py::arg("parameters"),
           py::arg("factory"), py::arg("details"));
}

// The conformance checks, spec strings, hashes and the command line's loader of Python policies.
void bind_policy_functions(py::module_& m) {
  m.def(
      "_check_policy",
      [](const PolicyRegistry& r, const std::string& spec) {
        std::vector<std::pair<std::string, std::vector<std::string>>> out;
        for (ConformanceCheck c : kConformanceChecks) {
          std::vector<std::string> problems;
          {
            py::gil_scoped_release unlocked;
            problems = conformance_problems(r, spec, c);
          }
          out.emplace_back(to_string(c), std::move(problems));
        }
        return out;
      },
      py::arg("registry"), py::arg("spec"));
  m.def(
      "parse_spec",
      [](const std::string& text) {
        try {
          const Spec s = parse_spec(text);
          return std::make_pair(s.name, s.params);
        } catch (const std::invalid_argument& e) {
          throw py::value_error(e.what());
        }
      },
      py::arg("text"), "(name, [(key, value), ...]) of `name(key=value,...)`");
  m.def(
      "fnv1a64_hex", [](const py::bytes& b) { return hex64(fnv1a64(std::string(b))); }, py::arg("data"));

  m.def(
      "_install_cli_loader",
      [](py::function load) {
        auto kept = std::make_shared<py::function>(std::move(load));
        new std::shared_ptr<py::function>(kept);  // kept for the life of the process
        cli::set_python_policy_loader([kept](const std::vector<std::string>& specs, RunOptions* o) {
          py::gil_scoped_acquire locked;
          try {
            // -> (Registry, [policy spec, ...])
            const py::tuple result = (*kept)(specs, o->base_dir);
            cli_registry() = result[0];
            o->registry = result[0].cast<PolicyRegistry*>();
            for (const py::handle s : result[1]) o->policies.push_back(s.cast<std::string>());
          } catch (py::error_already_set& e) {
            const std::string what = python_error_text(e);
            if (e.matches(PyExc_ValueError) || e.matches(PyExc_ImportError) ||
                e.matches(PyExc_AttributeError) || e.matches(PyExc_TypeError))
              throw UsageError("--python-policy: " + what);
            throw std::runtime_error("--python-policy: " + what);
          }
        });
      },
      py::arg("load"));
}

}  // namespace

void bind_policies(py::module_& m) {
  bind_episode_info(m);
  bind_registry(m);
  bind_policy_functions(m);
}

}  // namespace cambench::python
