#include "cambench/scenarios/scenario.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <set>

#include "cambench/astro/kepler.h"
#include "cambench/astro/time.h"
#include "cambench/astro/tle.h"
#include "cambench/base/files.h"
#include "cambench/base/format.h"
#include "cambench/base/spec_string.h"
#include "text_file.h"

namespace cambench {
namespace {
// The frame a tle source's states are in, written and checked by the bank.
constexpr std::string_view kTleFrame = "TEME of the window's start";
}  // namespace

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
  // Written only when not the default, so that banks of moving debris keep their bytes.
  if (s.debris_motion != "force-model") j["debris_motion"] = s.debris_motion;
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
    if (s.source.kind == "tle") {
      // The epoch of each set, for people reading the bank; the reader checks it against the lines.
      Json sets = Json::array();
      for (const auto& [line1, line2] : s.source.element_sets) {
        sets.push_back({{"line1", line1},
                        {"line2", line2},
                        {"epoch_utc", format_mjd2000_as_utc(parse_tle(line1, line2).epoch_mjd2000)}});
      }
      source["element_sets"] = std::move(sets);
      source["frame"] = kTleFrame;
    }
  }
  j["source"] = std::move(source);
  return j.dump();
}

namespace {

void decode_dynamics(const Json& j, const Reader& r, Scenario* s) {
  s->epoch_mjd2000 = r.number(j, "", "epoch_mjd2000");
  const Json& window = r.member(j, "", "window");
  if (r.number(window, "window", "start_s") != 0.0)
    r.fail("window.start_s", "the window starts at the epoch: expected 0");
  s->duration_s = r.number(window, "window", "end_s");
  s->force_model = r.text(j, "", "force_model");
  s->constants = r.text(j, "", "constants");
  s->mu_m3ps2 = r.number(j, "", "mu_m3ps2");
  const Json& impacts = r.member(j, "", "surface_impacts");
  if (!impacts.is_boolean()) r.fail("surface_impacts", "expected true or false");
  s->surface_impacts = impacts.get<bool>();
  if (j.contains("debris_motion")) s->debris_motion = r.text(j, "", "debris_motion");
  if (!r.member(j, "", "hbr_m").is_null()) s->hbr_m = r.number(j, "", "hbr_m");
}

std::optional<Mat6> decode_covariance(const Json& o, const Reader& r, const std::string& path) {
  const Json& cov = r.member(o, path, "covariance_rtn");
  if (cov.is_null()) return std::nullopt;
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
  return m;
}

// One object; `written` gets the elements the line gives beside the state, checked once the state is.
ScenarioObject decode_object(const Json& o, const Reader& r, std::size_t k, KeplerianElements* written) {
  const std::string path = "objects[" + std::to_string(k) + "]";
  ScenarioObject obj;
  obj.name = r.text(o, path, "name");
  const std::string role = r.text(o, path, "role");
  if (role != (k == 0 ? "protected" : "debris"))
    r.fail(path + ".role", k == 0 ? "the first object must be 'protected'" : "expected 'debris'");
  const Json& state = r.member(o, path, "state");
  obj.state = {r.vector3(state, path + ".state", "r_m"), r.vector3(state, path + ".state", "v_mps")};
  obj.radius_m = r.number(o, path, "radius_m");
  obj.fuel_mps = r.number(o, path, "fuel_mps");
  const Json& el = r.member(o, path, "elements");
  const std::string ep = path + ".elements";
  *written = {r.number(el, ep, "a_m"),      r.number(el, ep, "e"),
              r.number(el, ep, "i_rad"),    r.number(el, ep, "raan_rad"),
              r.number(el, ep, "argp_rad"), r.number(el, ep, "mean_anomaly_rad")};
  obj.covariance_rtn = decode_covariance(o, r, path);
  obj.covariance_epoch_s = r.number(o, path, "covariance_epoch_s");
  // Optional (banks written before it existed lack it).
  if (o.contains("nominal_tca_s") && !o["nominal_tca_s"].is_null())
    obj.nominal_tca_s = r.number(o, path, "nominal_tca_s");
  return obj;
}

// The elements are written for people reading the bank; the state is what counts, and they must agree.
void check_written_elements(const Scenario& s, const std::vector<KeplerianElements>& written,
                            const Reader& r) {
  for (std::size_t k = 0; k < written.size(); ++k) {
    const std::string ep = "objects[" + std::to_string(k) + "].elements";
    CartesianState from_elements;
    try {
      from_elements = elements_to_state(written[k], s.mu_m3ps2);
    } catch (const std::invalid_argument& e) {
      r.fail(ep, e.what());
    }
    const double dr = (from_elements.position_m - s.objects[k].state.position_m).norm();
    if (!(dr < 1e-3)) {
      char buffer[96];
      std::snprintf(buffer, sizeof(buffer), "disagree with the state (%.6g m apart)", dr);
      r.fail(ep, buffer);
    }
  }
}

ScenarioSource decode_source(const Json& j, const Reader& r) {
  const Json& source = r.member(j, "", "source");
  ScenarioSource out;
  out.kind = r.text(source, "source", "kind");
  if (out.kind == "generated") {
    out.generator = r.text(source, "source", "generator");
    const Json& seed = r.member(source, "source", "seed");
    const Json& index = r.member(source, "source", "index");
    if (!seed.is_number_unsigned()) r.fail("source.seed", "expected an unsigned integer");
    if (!index.is_number_integer()) r.fail("source.index", "expected an integer");
    out.seed = seed.get<std::uint64_t>();
    out.index = index.get<std::int64_t>();
    const Json& params = r.member(source, "source", "parameters");
    if (!params.is_object()) r.fail("source.parameters", "expected an object");
    for (auto it = params.begin(); it != params.end(); ++it)
      out.parameters.emplace_back(it.key(), r.number(params, "source.parameters", it.key().c_str()));
  } else if (out.kind == "cdm" || out.kind == "space-navigator" || out.kind == "tle") {
    out.file = r.text(source, "source", "file");
    if (out.kind == "cdm") out.message_id = r.text(source, "source", "message_id");
    if (out.kind == "tle") {
      const Json& sets = r.member(source, "source", "element_sets");
      if (!sets.is_array()) r.fail("source.element_sets", "expected an array");
      for (std::size_t k = 0; k < sets.size(); ++k) {
        const std::string at = "source.element_sets[" + std::to_string(k) + "]";
        if (!sets[k].is_object()) r.fail(at, "expected an object");
        const std::string line1 = r.text(sets[k], at, "line1");
        const std::string line2 = r.text(sets[k], at, "line2");
        TwoLineElementSet tle;
        try {
          tle = parse_tle(line1, line2, {at, 1});
        } catch (const TleError& e) {
          r.fail(at, e.what());
        }
        if (r.text(sets[k], at, "epoch_utc") != format_mjd2000_as_utc(tle.epoch_mjd2000))
          r.fail(at + ".epoch_utc", "disagrees with the epoch of the lines");
        out.element_sets.emplace_back(line1, line2);
      }
      if (r.text(source, "source", "frame") != kTleFrame)
        r.fail("source.frame", "expected \"" + std::string(kTleFrame) + "\"");
    }
  } else {
    r.fail("source.kind", quoted_value(out.kind) + " is not generated, cdm, space-navigator or tle");
  }
  return out;
}

}  // namespace

Scenario scenario_from_json_line(std::string_view line, const std::string& file, int line_number) {
  const Reader r(file, line_number);
  Json j;
  // A key given twice in one object would silently lose one of its values: refused, naming it.
  std::vector<std::set<std::string>> keys_by_depth;
  std::string duplicate;
  const Json::parser_callback_t check_keys = [&](int depth, Json::parse_event_t event, Json& parsed) {
    const auto level = static_cast<std::size_t>(depth);
    if (event == Json::parse_event_t::object_start) {
      if (keys_by_depth.size() <= level + 1) keys_by_depth.resize(level + 2);
      keys_by_depth[level + 1].clear();
    } else if (event == Json::parse_event_t::key && duplicate.empty()) {
      if (keys_by_depth.size() <= level) keys_by_depth.resize(level + 1);
      const std::string key = parsed.get<std::string>();
      if (!keys_by_depth[level].insert(key).second) duplicate = key;
    }
    return true;
  };
  try {
    j = Json::parse(line, check_keys);
  } catch (const Json::exception& e) {  // parse_error, and out_of_range for a number past double
    r.fail("line", std::string("not valid JSON (") + e.what() + ")");
  }
  if (!duplicate.empty()) r.fail(duplicate, "given twice in one object");
  if (!j.is_object()) r.fail("line", "expected a JSON object");
  const std::string schema = r.text(j, "", "schema");
  if (schema != kScenarioSchema)
    r.fail("schema", quoted_value(schema) + " is not " + std::string(kScenarioSchema));
  Scenario s;
  s.id = r.text(j, "", "id");
  decode_dynamics(j, r, &s);
  const Json& objects = r.member(j, "", "objects");
  if (!objects.is_array() || objects.empty()) r.fail("objects", "expected a non-empty array");
  std::vector<KeplerianElements> written(objects.size());
  for (std::size_t k = 0; k < objects.size(); ++k)
    s.objects.push_back(decode_object(objects[k], r, k, &written[k]));
  s.source = decode_source(j, r);
  if (const auto problem = scenario_problem(s)) r.fail(problem->field, problem->what);
  check_written_elements(s, written, r);
  return s;
}

std::vector<Scenario> read_bank(const std::string& path) {
  std::optional<std::string> text;
  try {
    text = read_text_file(path);
  } catch (const std::runtime_error& e) {
    throw BankError(e.what());  // a directory, a device, a binary file: still the bank's error
  }
  if (!text) throw BankError(path + ": cannot open the file");
  return parse_bank(*text, path);
}

std::vector<Scenario> parse_bank(std::string_view text, const std::string& path) {
  if (starts_with_byte_order_mark(text)) throw BankError(path + ":1: " + std::string(kByteOrderMarkMessage));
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
