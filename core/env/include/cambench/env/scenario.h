// A scenario: the objects of one conjunction episode at its epoch, the window, the dynamics and where
// it came from. The plain type and its one check (validate) live in core because the environment runs
// scenarios; reading and writing banks is the scenarios library's (cambench/scenarios/scenario.h).
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "cambench/base/types.h"

namespace cambench {

struct ScenarioObject {
  std::string name;
  CartesianState state;  // at the scenario epoch (t = 0), inertial, SI
  double radius_m = 0.0;
  double fuel_mps = 0.0;               // the protected object's delta-v budget; 0 for debris
  std::optional<Mat6> covariance_rtn;  // RTN position/velocity covariance, when the source has one,
  double covariance_epoch_s = 0.0;     // ... holding at this time of the scenario (CDM: the TCA)
  // Debris: the time of the closest approach it was made for (generator: its collision time; Space
  // Navigator: its file epoch; CDM: the TCA), when known. The observation model's bias shrinks
  // towards it.
  std::optional<double> nominal_tca_s;
};

struct ScenarioSource {
  std::string kind;        // "generated", "cdm", "space-navigator" or "tle"
  std::string file;        // cdm, space-navigator: the file read; tle: the files of the element sets
  std::string message_id;  // cdm
  std::string generator;   // generated: generator name and version
  std::uint64_t seed = 0;  // generated
  std::int64_t index = 0;  // generated: index in the bank
  std::vector<std::pair<std::string, double>> parameters;  // generated: the generator's parameters
  // tle: line 1 and line 2 of each object's element set, in the order of the objects.
  std::vector<std::pair<std::string, std::string>> element_sets;
};

struct Scenario {
  std::string id;
  double epoch_mjd2000 = 0.0;       // absolute time of t = 0
  double duration_s = 0.0;          // the window is [0, duration_s]
  std::string force_model = "j2";   // a ForceModel spec string
  std::string constants = "egm96";  // a named constants set
  double mu_m3ps2 = 0.0;            // the gravitational parameter used (a source may override the set's)
  // Whether reaching the Earth's surface ends a propagation (PropagatorOptions::detect_surface_impact).
  // Space Navigator's dynamics treat the Earth as a point, and 16 of its published debris have
  // perigees inside it; their scenarios say false, and only then may a perigee lie below the surface.
  bool surface_impacts = true;
  // How the debris move: "force-model" (like the protected object, by force_model) or "sgp4" (each by
  // SGP4 from its element set in source.element_sets, kind "tle" only; they never manoeuvre). The
  // protected object is always integrated by force_model.
  std::string debris_motion = "force-model";
  std::optional<double> hbr_m;          // combined hard-body radius, when the source gives one
  std::vector<ScenarioObject> objects;  // objects[0] is the protected object
  ScenarioSource source;
};

// What is wrong with a scenario: the field, named as in a bank line (`objects[2].radius_m`), and why.
struct ScenarioProblem {
  std::string field;
  std::string what;
};

inline constexpr std::size_t kMaxScenarioIdBytes = 256;
// An episode's window at most: a year (a run of such windows still ends; a CAM window is days).
inline constexpr double kMaxScenarioDurationS = 366.0 * 86400.0;

// Every text a bank line holds (id, object names, source file and message id) is valid UTF-8 without
// control characters, of at most this many bytes (the id: kMaxScenarioIdBytes).
inline constexpr std::size_t kMaxScenarioTextBytes = 4096;

// The one check of a scenario, shared by the bank reader, the importers and Environment::reset: an id
// (1 to kMaxScenarioIdBytes bytes) and texts as above,
// a positive window of at most a year (kMaxScenarioDurationS), known constants, a positive mu, a force model
// that parses, a positive hard-body radius if any, a protected object first, and for every object a finite
// state on a closed orbit (with its perigee above the surface when surface_impacts), a positive radius, fuel
// >= 0, a finite covariance and nominal TCA. The first problem found, or none.
std::optional<ScenarioProblem> scenario_problem(const Scenario& scenario);

// Thrown by validate: "scenario 'ID': FIELD: what".
class InvalidScenario : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};
void validate(const Scenario& scenario);

}  // namespace cambench
