#include "cambench/scenarios/scenario.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "cambench/core/constants.h"
#include "cambench/core/files.h"
#include "cambench/core/force_model.h"
#include "cambench/core/kepler.h"
#include "cambench/core/spec_string.h"
#include "text_file.h"

namespace cambench {
namespace {

using Json = nlohmann::ordered_json;

Json vec3(const Vec3& v) { return Json::array({v.x(), v.y(), v.z()}); }

// Lower triangle, row by row: 21 numbers for a 6x6.
Json lower_triangle(const Mat6& m) {
  Json out = Json::array();
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j <= i; ++j) out.push_back(m(i, j));
  }
  return out;
}

// Reads one line's fields, naming "FILE:LINE: field.path" in every error.
class Reader {
 public:
  Reader(const std::string& file, int line) : prefix_(file + ":" + std::to_string(line) + ": ") {}

  [[noreturn]] void fail(const std::string& field, const std::string& why) const {
    throw BankError(prefix_ + field + ": " + why);
  }

  const Json& member(const Json& parent, const std::string& path, const char* key) const {
    if (!parent.is_object()) fail(path, "expected an object");
    const auto it = parent.find(key);
    if (it == parent.end()) fail(join(path, key), "missing");
    return *it;
  }

  double number(const Json& parent, const std::string& path, const char* key) const {
    const Json& v = member(parent, path, key);
    if (!v.is_number()) fail(join(path, key), "expected a number");
    const double x = v.get<double>();
    if (!std::isfinite(x)) fail(join(path, key), "not finite");
    return x;
  }

  std::string text(const Json& parent, const std::string& path, const char* key) const {
    const Json& v = member(parent, path, key);
    if (!v.is_string()) fail(join(path, key), "expected a string");
    return v.get<std::string>();
  }

  Vec3 vector3(const Json& parent, const std::string& path, const char* key) const {
    const Json& v = member(parent, path, key);
    const std::string where = join(path, key);
    if (!v.is_array() || v.size() != 3) fail(where, "expected an array of 3 numbers");
    Vec3 out;
    for (int k = 0; k < 3; ++k) {
      if (!v[static_cast<std::size_t>(k)].is_number())
        fail(where + "[" + std::to_string(k) + "]", "expected a number");
      out[k] = v[static_cast<std::size_t>(k)].get<double>();
    }
    return out;
  }

  static std::string join(const std::string& path, const char* key) {
    return path.empty() ? key : path + "." + key;
  }

 private:
  std::string prefix_;
};

}  // namespace

std::string scenario_to_json_line(const Scenario& s) {
  Json j;
  j["schema"] = kScenarioSchema;
  j["id"] = s.id;
  j["epoch_mjd2000"] = s.epoch_mjd2000;
  j["window"] = {{"start_s", 0.0}, {"end_s", s.duration_s}};
  j["force_model"] = s.force_model;
  j["constants"] = s.constants;
  j["mu_m3ps2"] = s.mu_m3ps2;
  j["surface_impacts"] = s.surface_impacts;
  j["hbr_m"] = s.hbr_m ? Json(*s.hbr_m) : Json(nullptr);
  Json objects = Json::array();
  for (std::size_t k = 0; k < s.objects.size(); ++k) {
    const ScenarioObject& o = s.objects[k];
    const KeplerianElements el = state_to_elements(o.state, s.mu_m3ps2);
    Json obj;
    obj["name"] = o.name;
    obj["role"] = k == 0 ? "protected" : "debris";
    obj["state"] = {{"r_m", vec3(o.state.position_m)}, {"v_mps", vec3(o.state.velocity_mps)}};
    // For people reading the bank; the state is what counts, and the reader checks they agree.
    obj["elements"] = {{"a_m", el.a_m},           {"e", el.e},
                       {"i_rad", el.i_rad},       {"raan_rad", el.raan_rad},
                       {"argp_rad", el.argp_rad}, {"mean_anomaly_rad", el.mean_anomaly_rad}};
    obj["radius_m"] = o.radius_m;
    obj["fuel_mps"] = o.fuel_mps;
    obj["covariance_rtn"] = o.covariance_rtn ? lower_triangle(*o.covariance_rtn) : Json(nullptr);
    obj["covariance_epoch_s"] = o.covariance_epoch_s;
    obj["nominal_tca_s"] = o.nominal_tca_s ? Json(*o.nominal_tca_s) : Json(nullptr);
    objects.push_back(std::move(obj));
  }
  j["objects"] = std::move(objects);
  Json source;
  source["kind"] = s.source.kind;
  if (s.source.kind == "generated") {
    source["generator"] = s.source.generator;
    source["seed"] = s.source.seed;
    source["index"] = s.source.index;
    Json params = Json::object();
    for (const auto& [key, value] : s.source.parameters) params[key] = value;
    source["parameters"] = std::move(params);
  } else {
    source["file"] = s.source.file;
    if (s.source.kind == "cdm") source["message_id"] = s.source.message_id;
  }
  j["source"] = std::move(source);
  return j.dump();
}

Scenario scenario_from_json_line(std::string_view line, const std::string& file, int line_number) {
  const Reader r(file, line_number);
  Json j;
  try {
    j = Json::parse(line);
  } catch (const Json::parse_error& e) {
    r.fail("line", std::string("not valid JSON (") + e.what() + ")");
  }
  if (!j.is_object()) r.fail("line", "expected a JSON object");
  Scenario s;
  const std::string schema = r.text(j, "", "schema");
  if (schema != kScenarioSchema) {
    r.fail("schema", "'" + schema + "' is not " + std::string(kScenarioSchema));
  }
  s.id = r.text(j, "", "id");
  if (s.id.empty()) r.fail("id", "empty");
  s.epoch_mjd2000 = r.number(j, "", "epoch_mjd2000");
  const Json& window = r.member(j, "", "window");
  const double start = r.number(window, "window", "start_s");
  if (start != 0.0) r.fail("window.start_s", "the window starts at the epoch: expected 0");
  s.duration_s = r.number(window, "window", "end_s");
  if (!(s.duration_s > 0.0)) r.fail("window.end_s", "must be after window.start_s");
  s.force_model = r.text(j, "", "force_model");
  s.constants = r.text(j, "", "constants");
  Constants constants;
  try {
    constants = constants_by_name(s.constants);
  } catch (const std::invalid_argument& e) {
    r.fail("constants", e.what());
  }
  s.mu_m3ps2 = r.number(j, "", "mu_m3ps2");
  if (!(s.mu_m3ps2 > 0.0)) r.fail("mu_m3ps2", "must be positive");
  constants.mu_m3ps2 = s.mu_m3ps2;
  const Json& impacts = r.member(j, "", "surface_impacts");
  if (!impacts.is_boolean()) r.fail("surface_impacts", "expected true or false");
  s.surface_impacts = impacts.get<bool>();
  try {
    (void)ForceModel::parse(s.force_model, constants);
  } catch (const std::invalid_argument& e) {
    r.fail("force_model", e.what());
  }
  const Json& hbr = r.member(j, "", "hbr_m");
  if (!hbr.is_null()) {
    s.hbr_m = r.number(j, "", "hbr_m");
    if (!(*s.hbr_m > 0.0)) r.fail("hbr_m", "must be positive");
  }
  const Json& objects = r.member(j, "", "objects");
  if (!objects.is_array() || objects.empty()) r.fail("objects", "expected a non-empty array");
  for (std::size_t k = 0; k < objects.size(); ++k) {
    const std::string path = "objects[" + std::to_string(k) + "]";
    const Json& o = objects[k];
    ScenarioObject obj;
    obj.name = r.text(o, path, "name");
    const std::string role = r.text(o, path, "role");
    if (role != (k == 0 ? "protected" : "debris")) {
      r.fail(path + ".role", k == 0 ? "the first object must be 'protected'" : "expected 'debris'");
    }
    const Json& state = r.member(o, path, "state");
    obj.state = {r.vector3(state, path + ".state", "r_m"), r.vector3(state, path + ".state", "v_mps")};
    obj.radius_m = r.number(o, path, "radius_m");
    if (!(obj.radius_m > 0.0)) r.fail(path + ".radius_m", "must be positive");
    obj.fuel_mps = r.number(o, path, "fuel_mps");
    if (obj.fuel_mps < 0.0) r.fail(path + ".fuel_mps", "must not be negative");
    KeplerianElements el;
    try {
      el = state_to_elements(obj.state, s.mu_m3ps2);
    } catch (const std::invalid_argument& e) {
      r.fail(path + ".state", e.what());
    }
    // With no surface, only a closed orbit is required (a radius of 0 makes the perigee check moot).
    if (const auto problem = orbit_problem(el, s.surface_impacts ? constants.radius_m : 0.0)) {
      r.fail(path + ".state", *problem);
    }
    const Json& written = r.member(o, path, "elements");
    const std::string ep = path + ".elements";
    const KeplerianElements given{
        r.number(written, ep, "a_m"),      r.number(written, ep, "e"),
        r.number(written, ep, "i_rad"),    r.number(written, ep, "raan_rad"),
        r.number(written, ep, "argp_rad"), r.number(written, ep, "mean_anomaly_rad")};
    CartesianState from_elements;
    try {
      from_elements = elements_to_state(given, s.mu_m3ps2);
    } catch (const std::invalid_argument& e) {
      r.fail(ep, e.what());
    }
    const double dr = (from_elements.position_m - obj.state.position_m).norm();
    if (!(dr < 1e-3)) {
      char buffer[96];
      std::snprintf(buffer, sizeof(buffer), "disagree with the state (%.6g m apart)", dr);
      r.fail(ep, buffer);
    }
    const Json& cov = r.member(o, path, "covariance_rtn");
    if (!cov.is_null()) {
      if (!cov.is_array() || cov.size() != 21)
        r.fail(path + ".covariance_rtn", "expected 21 numbers (lower triangle)");
      Mat6 m;
      std::size_t n = 0;
      for (int i = 0; i < 6; ++i) {
        for (int jj = 0; jj <= i; ++jj, ++n) {
          if (!cov[n].is_number())
            r.fail(path + ".covariance_rtn[" + std::to_string(n) + "]", "expected a number");
          m(i, jj) = m(jj, i) = cov[n].get<double>();
        }
      }
      obj.covariance_rtn = m;
    }
    obj.covariance_epoch_s = r.number(o, path, "covariance_epoch_s");
    // Optional (banks written before it existed lack it).
    if (o.contains("nominal_tca_s") && !o["nominal_tca_s"].is_null()) {
      obj.nominal_tca_s = r.number(o, path, "nominal_tca_s");
    }
    s.objects.push_back(std::move(obj));
  }
  const Json& source = r.member(j, "", "source");
  s.source.kind = r.text(source, "source", "kind");
  if (s.source.kind == "generated") {
    s.source.generator = r.text(source, "source", "generator");
    const Json& seed = r.member(source, "source", "seed");
    const Json& index = r.member(source, "source", "index");
    if (!seed.is_number_unsigned()) r.fail("source.seed", "expected an unsigned integer");
    if (!index.is_number_integer()) r.fail("source.index", "expected an integer");
    s.source.seed = seed.get<std::uint64_t>();
    s.source.index = index.get<std::int64_t>();
    const Json& params = r.member(source, "source", "parameters");
    if (!params.is_object()) r.fail("source.parameters", "expected an object");
    for (auto it = params.begin(); it != params.end(); ++it) {
      s.source.parameters.emplace_back(it.key(), r.number(params, "source.parameters", it.key().c_str()));
    }
  } else if (s.source.kind == "cdm" || s.source.kind == "space-navigator") {
    s.source.file = r.text(source, "source", "file");
    if (s.source.kind == "cdm") s.source.message_id = r.text(source, "source", "message_id");
  } else {
    r.fail("source.kind", "'" + s.source.kind + "' is not generated, cdm or space-navigator");
  }
  return s;
}

std::vector<Scenario> read_bank(const std::string& path) {
  const std::optional<std::string> text = read_text_file(path);
  if (!text) throw BankError(path + ": cannot open the file");
  return parse_bank(*text, path);
}

std::vector<Scenario> parse_bank(std::string_view text, const std::string& path) {
  std::vector<Scenario> bank;
  int line_number = 0;
  for (const std::string_view line : split(text, '\n')) {
    ++line_number;
    if (detail::trim_line(line).empty()) continue;
    bank.push_back(scenario_from_json_line(line, path, line_number));
  }
  return bank;
}

std::string bank_text(const std::vector<Scenario>& scenarios) {
  std::string text;
  for (const Scenario& s : scenarios) text += scenario_to_json_line(s) + "\n";
  return text;
}

void write_bank(const std::string& path, const std::vector<Scenario>& scenarios) {
  try {
    write_file_atomically(path, bank_text(scenarios));
  } catch (const std::runtime_error& e) {
    throw BankError(e.what());
  }
}

}  // namespace cambench
