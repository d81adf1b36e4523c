// Banks and scenarios: load, parse, generate, import, iterate (docs/python.md, "Banks").
#include <pybind11/stl.h>

#include <climits>
#include <optional>
#include <set>

#include "bindings.h"
#include "cambench/scenarios/generator.h"
#include "cambench/scenarios/importers.h"
#include "cambench/scenarios/scenario.h"

namespace cambench::python {

namespace {

Bank make_bank(std::vector<Scenario> scenarios, std::string name) {
  std::set<std::string> ids;
  for (const Scenario& s : scenarios) {
    if (!ids.insert(s.id).second) throw py::value_error(name + ": scenario id '" + s.id + "' appears twice");
  }
  return {std::make_shared<const std::vector<Scenario>>(std::move(scenarios)), std::move(name)};
}

std::size_t index_of(const Bank& bank, const py::handle& key) {
  const auto& s = *bank.scenarios;
  if (py::isinstance<py::str>(key)) {
    const std::string id = key.cast<std::string>();
    for (std::size_t k = 0; k < s.size(); ++k)
      if (s[k].id == id) return k;
    throw py::key_error("no scenario '" + id + "' in " + bank.name);
  }
  const std::optional<long long> index = integer_of(key);
  if (!index) throw py::type_error("a bank is indexed by a position (int) or a scenario id (str)");
  const auto n = static_cast<long long>(s.size());
  long long k = *index;
  if (k < 0) k += n;
  if (k < 0 || k >= n)
    throw py::index_error("scenario index out of range (the bank holds " + std::to_string(n) + ")");
  return static_cast<std::size_t>(k);
}

std::vector<std::string> paths_from(const py::handle& paths) {
  std::vector<std::string> out;
  const py::module_ os = py::module_::import("os");
  if (py::isinstance<py::str>(paths) || py::hasattr(paths, "__fspath__")) {
    out.push_back(os.attr("fspath")(paths).cast<std::string>());
    return out;
  }
  for (const py::handle p : paths) out.push_back(os.attr("fspath")(p).cast<std::string>());
  if (out.empty()) throw py::value_error("no file given");
  return out;
}

py::dict object_dict(const ScenarioObject& o) {
  py::dict d;
  d["name"] = o.name;
  d["state"] = to_array(o.state);
  d["radius_m"] = o.radius_m;
  d["fuel_mps"] = o.fuel_mps;
  d["nominal_tca_s"] = o.nominal_tca_s ? py::cast(*o.nominal_tca_s) : py::none();
  return d;
}

void bind_scenario(py::module_& m) {
  py::class_<Scenario>(m, "Scenario", "One conjunction episode's objects, window and dynamics (read-only).")
      .def_readonly("id", &Scenario::id)
      .def_readonly("epoch_mjd2000", &Scenario::epoch_mjd2000)
      .def_readonly("duration_s", &Scenario::duration_s)
      .def_readonly("force_model", &Scenario::force_model)
      .def_readonly("constants", &Scenario::constants)
      .def_readonly("mu_m3ps2", &Scenario::mu_m3ps2)
      .def_readonly("surface_impacts", &Scenario::surface_impacts)
      .def_readonly("hbr_m", &Scenario::hbr_m)
      .def_property_readonly("n_debris",
                             [](const Scenario& s) { return static_cast<int>(s.objects.size()) - 1; })
      .def_property_readonly("source", [](const Scenario& s) { return s.source.kind; })
      .def_property_readonly(
          "objects",
          [](const Scenario& s) {
            py::list l;
            for (const ScenarioObject& o : s.objects) l.append(object_dict(o));
            return l;
          },
          "the protected object first, then the debris: dicts of name, state (6,), "
          "radius_m, fuel_mps, nominal_tca_s")
      .def("to_json", &scenario_to_json_line, "the scenario as its bank line (cambench.scenario/1)")
      .def(py::pickle([](const Scenario& s) { return scenario_to_json_line(s); },
                      [](const std::string& line) {
                        std::vector<Scenario> one = parse_bank(line, "<pickled scenario>");
                        if (one.size() != 1)
                          throw py::value_error("Scenario: a pickled scenario is one bank line");
                        return std::move(one.front());
                      }))
      .def("__repr__", [](const Scenario& s) {
        return "<cambench.Scenario '" + s.id + "': " + std::to_string(s.objects.size() - 1) + " debris, " +
               std::to_string(s.duration_s) + " s>";
      });
}

void bind_bank(py::module_& m) {
  py::class_<Bank>(m, "Bank", "An ordered bank of scenarios with unique ids (read-only).")
      .def(py::init([](std::vector<Scenario> scenarios) {
             for (const Scenario& s : scenarios) validate(s);
             return make_bank(std::move(scenarios), "<scenarios>");
           }),
           py::arg("scenarios"))
      .def_readonly("name", &Bank::name)
      .def("__len__", [](const Bank& b) { return b.scenarios->size(); })
      .def("__getitem__",
           [](const Bank& b, const py::handle& key) { return (*b.scenarios)[index_of(b, key)]; })
      .def("__contains__",
           [](const Bank& b, const std::string& id) {
             for (const Scenario& s : *b.scenarios)
               if (s.id == id) return true;
             return false;
           })
      .def(
          "__iter__",
          [](const Bank& b) { return py::make_iterator(b.scenarios->begin(), b.scenarios->end()); },
          py::keep_alive<0, 1>())
      .def_property_readonly("ids",
                             [](const Bank& b) {
                               std::vector<std::string> ids;
                               for (const Scenario& s : *b.scenarios) ids.push_back(s.id);
                               return ids;
                             })
      .def(
          "index", [](const Bank& b, const std::string& id) { return index_of(b, py::str(id)); },
          "the position of the scenario with this id")
      .def(
          "text", [](const Bank& b) { return bank_text(*b.scenarios); }, "the bank file's bytes")
      .def(
          "save",
          [](const Bank& b, const py::handle& path) {
            const std::string p = py::module_::import("os").attr("fspath")(path).cast<std::string>();
            py::gil_scoped_release unlocked;
            write_bank(p, *b.scenarios);
          },
          py::arg("path"), "writes the bank (JSON Lines) atomically")
      // Pickled by its text (the bank file's bytes) and name, so that it crosses process boundaries
      // (AsyncVectorEnv with spawn, SB3's SubprocVecEnv) and deep copies as the same bank.
      .def(py::pickle([](const Bank& b) { return py::make_tuple(bank_text(*b.scenarios), b.name); },
                      [](const py::tuple& state) {
                        if (state.size() != 2) throw py::value_error("Bank: a pickled bank is (text, name)");
                        const auto name = state[1].cast<std::string>();
                        return make_bank(parse_bank(state[0].cast<std::string>(), name), name);
                      }))
      .def("__repr__", [](const Bank& b) {
        return "<cambench.Bank " + b.name + ": " + std::to_string(b.scenarios->size()) + " scenarios>";
      });
}

// load_bank, parse_bank and generate.
void bind_bank_sources(py::module_& m) {
  m.def(
      "load_bank",
      [](const py::handle& path) {
        const std::string p = py::module_::import("os").attr("fspath")(path).cast<std::string>();
        std::vector<Scenario> s;
        {
          py::gil_scoped_release unlocked;
          s = read_bank(p);
        }
        return make_bank(std::move(s), p);
      },
      py::arg("path"),
      "reads a bank file (JSON Lines); BankError names the line and field that do not parse");
  m.def(
      "parse_bank",
      [](const std::string& text, const std::string& name) {
        return make_bank(parse_bank(text, name), name);
      },
      py::arg("text"), py::arg("name") = "<string>", "a bank from its text; errors name `name`");
  m.def(
      "generate",
      [](long long count, const py::object& seed_object, int threads, const py::kwargs& params) {
        if (count < 1 || count > kMaxGeneratedScenarios)
          throw py::value_error("count must be in 1.." + std::to_string(kMaxGeneratedScenarios));
        // The seeds `cambench generate --seed` takes: an int (not a bool) in [0, 2^63 - 1].
        const auto out_of_range = [&] {
          return py::value_error("seed must be an int in [0, " + std::to_string(LLONG_MAX) + "], got " +
                                 py::repr(seed_object).cast<std::string>());
        };
        std::optional<long long> given;
        try {
          given = integer_of(seed_object);
        } catch (const py::value_error&) {
          throw out_of_range();
        }
        if (!given || *given < 0) throw out_of_range();
        const long long seed = *given;
        if (threads < 1 || threads > 256) throw py::value_error("threads must be in 1..256");
        GeneratorOptions o;
        for (const auto& [key, value] : overrides_from(py::dict(params))) o.set(key, value);
        std::string why;
        if (!o.IsValid(&why)) throw py::value_error(why);
        std::vector<Scenario> s;
        {
          py::gil_scoped_release unlocked;
          s = generate_bank(o, static_cast<std::uint64_t>(seed), count, threads);
        }
        return make_bank(std::move(s), "generate(seed=" + std::to_string(seed) + ")");
      },
      py::arg("count"), py::arg("seed"), py::kw_only(), py::arg("threads") = 1,
      "the bank `cambench generate --count COUNT --seed SEED --param key=value` writes, from the generator's "
      "parameters as keywords (n_debris=5, randomised=1, ...)");
}

void bind_importers(py::module_& m) {
  m.def(
      "import_space_navigator",
      [](const py::handle& paths) {
        std::vector<Scenario> s;
        for (const std::string& p : paths_from(paths))
          s.push_back(scenario_from_space_navigator(read_space_navigator_file(p)));
        return make_bank(std::move(s), "space-navigator");
      },
      py::arg("paths"), "a bank of Space Navigator scenario files (one path or several)");
  m.def(
      "import_cdm",
      [](const py::handle& paths, double lead_days, const std::string& force_model,
         std::optional<double> hbr_m, double fuel_mps) {
        CdmImportOptions o;
        o.lead_days = lead_days;
        o.force_model = force_model;
        o.hbr_m = hbr_m;
        o.fuel_mps = fuel_mps;
        if (std::string why; !o.IsValid(&why)) throw py::value_error(why);
        std::vector<Scenario> s;
        for (const std::string& p : paths_from(paths)) {
          const Cdm cdm = read_cdm_file(p);
          s.push_back(scenario_from_cdm(cdm, o));
          // What `cambench import` says on stderr: written as given, but not silently.
          for (const std::string& note : cdm_covariance_notes(cdm)) {
            const std::string message = p + ": " + note + "; written as given";
            if (PyErr_WarnEx(PyExc_UserWarning, message.c_str(), 1) != 0) throw py::error_already_set();
          }
        }
        return make_bank(std::move(s), "cdm");
      },
      py::arg("paths"), py::kw_only(), py::arg("lead_days") = 1.0, py::arg("force_model") = "j2",
      py::arg("hbr_m") = py::none(), py::arg("fuel_mps") = 10.0,
      "a bank of CCSDS CDMs, OBJECT1 protected (as `cambench import --cdm`)");
}

}  // namespace

void bind_banks(py::module_& m) {
  bind_scenario(m);
  bind_bank(m);
  bind_bank_sources(m);
  bind_importers(m);
}

}  // namespace cambench::python
