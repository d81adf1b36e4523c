#include "cambench/env/scenario.h"

#include <cmath>
#include <string_view>
#include <utility>

#include "cambench/astro/constants.h"
#include "cambench/astro/force_model.h"
#include "cambench/astro/kepler.h"
#include "cambench/astro/tle.h"
#include "cambench/base/format.h"
#include "cambench/conjunction/covariance.h"

namespace cambench {

namespace {

// The first byte offset where `text` stops being UTF-8 (RFC 3629: no overlong forms, no surrogates,
// nothing past U+10FFFF), or npos.
std::size_t invalid_utf8_at(std::string_view text) {
  std::size_t k = 0;
  while (k < text.size()) {
    const auto b = static_cast<unsigned char>(text[k]);
    int length = 0;
    unsigned char low = 0x80, high = 0xbf;  // the allowed range of the second byte
    if (b < 0x80) {
      length = 1;
    } else if (b >= 0xc2 && b <= 0xdf) {
      length = 2;
    } else if (b >= 0xe0 && b <= 0xef) {
      length = 3;
      if (b == 0xe0) low = 0xa0;   // overlong
      if (b == 0xed) high = 0x9f;  // surrogates
    } else if (b >= 0xf0 && b <= 0xf4) {
      length = 4;
      if (b == 0xf0) low = 0x90;   // overlong
      if (b == 0xf4) high = 0x8f;  // past U+10FFFF
    } else {
      return k;
    }
    if (k + length > text.size()) return k;
    for (int i = 1; i < length; ++i) {
      const auto c = static_cast<unsigned char>(text[k + i]);
      if (i == 1 ? (c < low || c > high) : (c < 0x80 || c > 0xbf)) return k;
    }
    k += length;
  }
  return std::string_view::npos;
}

// A text written into a bank line: printable UTF-8 of bounded length (a NUL or a newline would cut or
// split a CSV row or a message; invalid UTF-8 cannot be written as JSON).
std::optional<std::string> text_problem(std::string_view text, std::size_t max_bytes) {
  if (text.size() > max_bytes) return "longer than " + std::to_string(max_bytes) + " bytes";
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte == 0x7f) return "holds a control character (byte " + std::to_string(byte) + ")";
  }
  if (const std::size_t at = invalid_utf8_at(text); at != std::string_view::npos)
    return "is not valid UTF-8 (byte " + std::to_string(static_cast<unsigned char>(text[at])) +
           " at offset " + std::to_string(at) + ")";
  return std::nullopt;
}

std::optional<ScenarioProblem> object_problem(const ScenarioObject& o, const std::string& path,
                                              double mu_m3ps2, double surface_radius_m) {
  const auto problem = [&](const char* field, std::string what) {
    return ScenarioProblem{path + "." + field, std::move(what)};
  };
  if (auto why = text_problem(o.name, kMaxScenarioTextBytes)) return problem("name", std::move(*why));
  if (!o.state.position_m.allFinite() || !o.state.velocity_mps.allFinite())
    return problem("state", "not finite");
  KeplerianElements elements;
  try {
    elements = state_to_elements(o.state, mu_m3ps2);
  } catch (const std::invalid_argument& e) {
    return problem("state", e.what());
  }
  // Without a surface only a closed orbit is required (a radius of 0 makes the perigee check moot).
  if (const auto why = orbit_problem(elements, surface_radius_m)) return problem("state", *why);
  if (!(o.radius_m > 0.0) || !std::isfinite(o.radius_m)) return problem("radius_m", "must be positive");
  if (!(o.fuel_mps >= 0.0) || !std::isfinite(o.fuel_mps)) return problem("fuel_mps", "must not be negative");
  if (o.covariance_rtn) {
    // The position block is what collision probability reads; defects of the velocity part (the
    // CCSDS examples have one) are left as the source wrote them.
    if (!o.covariance_rtn->allFinite()) return problem("covariance_rtn", "not finite");
    if (const auto p = covariance_entry_problem(Mat3(o.covariance_rtn->topLeftCorner<3, 3>()))) {
      // Named by its place in the lower triangle, as the bank writes it.
      const int n = p->row * (p->row + 1) / 2 + p->col;
      return problem(("covariance_rtn[" + std::to_string(n) + "]").c_str(), p->what);
    }
  }
  if (!std::isfinite(o.covariance_epoch_s)) return problem("covariance_epoch_s", "not finite");
  if (o.nominal_tca_s && !std::isfinite(*o.nominal_tca_s)) return problem("nominal_tca_s", "not finite");
  return std::nullopt;
}

}  // namespace

std::optional<ScenarioProblem> scenario_problem(const Scenario& s) {
  if (s.id.empty()) return ScenarioProblem{"id", "empty"};
  // An id is a field of every CSV row and a part of messages: printable text of bounded length (UTF-8
  // is fine), never a control character that would cut or split a row.
  if (auto why = text_problem(s.id, kMaxScenarioIdBytes)) return ScenarioProblem{"id", std::move(*why)};
  for (const auto& [field, text] : {std::pair<const char*, const std::string*>{"source.file", &s.source.file},
                                    {"source.message_id", &s.source.message_id},
                                    {"source.kind", &s.source.kind},
                                    {"source.generator", &s.source.generator}}) {
    if (auto why = text_problem(*text, kMaxScenarioTextBytes)) return ScenarioProblem{field, std::move(*why)};
  }
  if (s.debris_motion != "force-model" && s.debris_motion != "sgp4")
    return ScenarioProblem{"debris_motion", quoted_value(s.debris_motion) + " is not force-model or sgp4"};
  if (s.debris_motion == "sgp4" && s.source.kind != "tle")
    return ScenarioProblem{"debris_motion", "sgp4 needs the element sets of a tle source"};
  if (s.debris_motion == "sgp4") {
    for (std::size_t k = 0; k < s.source.element_sets.size(); ++k) {
      try {
        (void)parse_tle(s.source.element_sets[k].first, s.source.element_sets[k].second);
      } catch (const TleError& e) {
        return ScenarioProblem{"source.element_sets[" + std::to_string(k) + "]", e.what()};
      }
    }
  }
  if (s.source.kind == "tle" && s.source.element_sets.size() != s.objects.size()) {
    return ScenarioProblem{"source.element_sets", std::to_string(s.source.element_sets.size()) +
                                                      " element sets for " +
                                                      std::to_string(s.objects.size()) + " objects"};
  }
  for (const auto& [line1, line2] : s.source.element_sets) {
    for (const std::string* line : {&line1, &line2}) {
      if (auto why = text_problem(*line, kMaxScenarioTextBytes))
        return ScenarioProblem{"source.element_sets", *why};
    }
  }
  if (!std::isfinite(s.epoch_mjd2000)) return ScenarioProblem{"epoch_mjd2000", "not finite"};
  if (!(s.duration_s > 0.0) || !std::isfinite(s.duration_s))
    return ScenarioProblem{"window.end_s", "must be after window.start_s"};
  if (s.duration_s > kMaxScenarioDurationS)
    return ScenarioProblem{
        "window.end_s", "the window is longer than a year (" + std::to_string(kMaxScenarioDurationS) + " s)"};
  Constants constants;
  try {
    constants = constants_by_name(s.constants);
  } catch (const std::invalid_argument& e) {
    return ScenarioProblem{"constants", e.what()};
  }
  if (!(s.mu_m3ps2 > 0.0) || !std::isfinite(s.mu_m3ps2))
    return ScenarioProblem{"mu_m3ps2", "must be positive"};
  constants.mu_m3ps2 = s.mu_m3ps2;
  try {
    (void)ForceModel::parse(s.force_model, constants);
  } catch (const std::invalid_argument& e) {
    return ScenarioProblem{"force_model", e.what()};
  }
  if (s.hbr_m && (!(*s.hbr_m > 0.0) || !std::isfinite(*s.hbr_m)))
    return ScenarioProblem{"hbr_m", "must be positive"};
  if (s.objects.empty()) return ScenarioProblem{"objects", "none (the first is the protected object)"};
  const double surface_radius_m = s.surface_impacts ? constants.radius_m : 0.0;
  for (std::size_t k = 0; k < s.objects.size(); ++k) {
    const std::string path = "objects[" + std::to_string(k) + "]";
    if (auto p = object_problem(s.objects[k], path, s.mu_m3ps2, surface_radius_m)) return p;
  }
  return std::nullopt;
}

void validate(const Scenario& scenario) {
  if (const auto p = scenario_problem(scenario))
    throw InvalidScenario("scenario '" + scenario.id + "': " + p->field + ": " + p->what);
}

}  // namespace cambench
