#include "propagate_command.h"

#include <cmath>
#include <iostream>
#include <memory>
#include <string>

#include "cambench/astro/constants.h"
#include "cambench/astro/force_model.h"
#include "cambench/astro/propagator.h"
#include "cambench/astro/sgp4.h"
#include "cambench/astro/time.h"
#include "cambench/astro/tle.h"
#include "cambench/base/format.h"
#include "cli_common.h"
#include "screen_command.h"

namespace cambench::cli {
namespace {

struct PropagateArgs {
  std::string state;
  std::string duration;
  std::string force_model = "j2";
  std::string step = "60";
  std::string constants = "egm96";
  std::string mu, radius, j2;
  std::string rtol = format_double(PropagatorOptions{}.rtol);
  // SGP4 instead: an element set from a file (--tle, --catalog) or given as its two lines.
  std::string tle_file, catalog, line1, line2;
  std::string start = "0";
  std::string sgp4_mode = "i";
};

// Output rows at 0, step, 2 step, ... and exactly at the duration (either sign); throws UsageError.
std::vector<double> output_times_s(const PropagateArgs& args) {
  const double duration_s = parse_number(args.duration, "--duration");
  const double step_s = parse_number(args.step, "--step");
  if (!(step_s > 0.0)) throw UsageError("--step: must be positive, got " + args.step);
  if (std::abs(duration_s) / step_s > 1e7)
    throw UsageError("--step: more than 1e7 output rows; use a larger step");
  std::vector<double> grid;
  const double sign = duration_s < 0.0 ? -1.0 : 1.0;
  for (long k = 1; static_cast<double>(k) * step_s < std::abs(duration_s); ++k) {
    grid.push_back(sign * static_cast<double>(k) * step_s);
  }
  if (duration_s != 0.0) grid.push_back(duration_s);
  return grid;
}

std::string csv_row(double t_s, const CartesianState& s) {
  std::string row = format_double(t_s);
  for (int k = 0; k < 3; ++k) row += "," + format_double(s.position_m[k]);
  for (int k = 0; k < 3; ++k) row += "," + format_double(s.velocity_mps[k]);
  return row + "\n";
}

constexpr const char* kStateCsvHeader = "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps\n";

// SGP4 states in TEME. The time column counts from the element set's epoch when --start is a number
// of seconds (default 0), from --start itself when it is a UTC time.
int run_sgp4_propagate(const PropagateArgs& args) {
  const TwoLineElementSet tle =
      select_element_set(args.tle_file, args.catalog, args.line1, args.line2, "--tle");
  const Sgp4Mode mode = parse_sgp4_mode(args.sgp4_mode);
  double start_s_from_epoch = 0.0;
  double t_column_offset_s = 0.0;
  if (args.start.find('T') != std::string::npos) {
    double start_mjd2000 = 0.0;
    try {
      start_mjd2000 = parse_utc_to_mjd2000(args.start);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--start: ") + e.what());
    }
    start_s_from_epoch = (start_mjd2000 - tle.epoch_mjd2000) * 86400.0;
  } else {
    start_s_from_epoch = parse_number(args.start, "--start");
    t_column_offset_s = start_s_from_epoch;
  }
  std::vector<double> times = output_times_s(args);
  times.insert(times.begin(), 0.0);
  // 100 years either side of the epoch: far beyond any use of a mean element set, still finite.
  constexpr double kMaxSecondsFromEpoch = 100.0 * 365.25 * 86400.0;
  if (std::abs(start_s_from_epoch) + std::abs(times.back()) > kMaxSecondsFromEpoch) {
    throw UsageError("--start/--duration: more than 100 years from the element set's epoch");
  }
  const Sgp4 sgp4(tle, mode);
  std::string csv = kStateCsvHeader;
  for (const double t : times) {
    const double minutes = (start_s_from_epoch + t) / 60.0;
    csv += csv_row(t_column_offset_s + t, sgp4.state_at_minutes(minutes));
  }
  std::cout << csv;
  return kExitOk;
}

int run_propagate(const PropagateArgs& args) {
  const bool sgp4 = !args.tle_file.empty() || !args.line1.empty() || !args.line2.empty();
  if (sgp4 && !args.state.empty())
    throw UsageError("--state and --tle (or --line1/--line2) exclude each other");
  if (sgp4) return run_sgp4_propagate(args);
  if (args.state.empty()) throw UsageError("--state is required (or --tle FILE, or --line1 and --line2)");
  if (!args.catalog.empty()) throw UsageError("--catalog selects an object of a --tle file");
  if (args.start != "0") throw UsageError("--start applies to --tle: a --state starts at t = 0");
  const std::vector<double> x = parse_number_list(args.state, "--state", {"x", "y", "z", "vx", "vy", "vz"});
  const std::vector<double> grid = output_times_s(args);

  Constants constants;
  try {
    constants = constants_by_name(args.constants);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--constants: ") + e.what());
  }
  if (!args.mu.empty() || !args.radius.empty() || !args.j2.empty()) constants.name += " (overridden)";
  if (!args.mu.empty()) constants.mu_m3ps2 = parse_number(args.mu, "--mu");
  if (!args.radius.empty()) constants.radius_m = parse_number(args.radius, "--radius");
  if (!args.j2.empty()) constants.zonal[2] = parse_number(args.j2, "--j2");
  if (!(constants.mu_m3ps2 > 0.0)) throw UsageError("--mu: must be positive");
  if (!(constants.radius_m > 0.0)) throw UsageError("--radius: must be positive");

  std::unique_ptr<ForceModel> model;
  try {
    model = std::make_unique<ForceModel>(ForceModel::parse(args.force_model, constants));
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--force-model: ") + e.what());
  }

  PropagatorOptions options = PropagatorOptions::for_rtol(parse_number(args.rtol, "--rtol"));
  std::string why;
  if (!options.IsValid(&why)) throw UsageError("--rtol: " + why);

  const CartesianState start{Vec3(x[0], x[1], x[2]), Vec3(x[3], x[4], x[5])};
  const double r0 = start.position_m.norm();
  if (!(r0 > constants.radius_m)) {
    throw UsageError("--state: position radius " + format_double(r0) +
                     " m is not above the Earth's surface (" + format_double(constants.radius_m) +
                     " m, constants " + constants.name + ")");
  }

  // The CSV is built in memory and written only on success, so a failure leaves no partial table.
  std::string csv = kStateCsvHeader;
  csv += csv_row(0.0, start);
  Propagator propagator(*model, 0.0, {start}, options);
  propagator.sample(grid, [&](double t, const std::vector<CartesianState>& s) { csv += csv_row(t, s[0]); });
  std::cout << csv;
  return kExitOk;  // main checks that the output was written
}

}  // namespace

std::function<int()> add_propagate_command(CLI::App& app) {
  auto args = std::make_shared<PropagateArgs>();
  CLI::App* cmd =
      app.add_subcommand("propagate",
                         "Propagate one object from a Cartesian state (CVODE) or an element set (SGP4); CSV "
                         "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps on stdout");
  cmd->add_option("--state", args->state, "Initial inertial state x,y,z,vx,vy,vz (m, m/s)");
  CLI::Option* tle = cmd->add_option(
      "--tle", args->tle_file,
      "SGP4 instead: a file of element sets (TEME states; --force-model and the constants do not "
      "apply)");
  cmd->add_option("--catalog", args->catalog,
                  "The object of the --tle file (NORAD number; Alpha-5 as A0001 or 100001)");
  CLI::Option* line1 = cmd->add_option("--line1", args->line1, "SGP4 from these two lines instead of a file");
  cmd->add_option("--line2", args->line2, "The element set's line 2");
  cmd->add_option("--start", args->start,
                  "With --tle: the first row, seconds from the epoch (the time column counts from the epoch) "
                  "or a UTC time YYYY-MM-DDThh:mm:ss (the time column counts from it)")
      ->capture_default_str();
  cmd->add_option("--sgp4-mode", args->sgp4_mode, "SGP4 operation mode: i (improved) or a (AFSPC)")
      ->capture_default_str();
  cmd->add_option("--duration", args->duration, "Duration in seconds (negative: backwards)")->required();
  cmd->add_option("--force-model", args->force_model,
                  "Force model: two-body, j2, zonal[(degree=N)], optionally +drag[(cd=C,area_to_mass=A)]")
      ->capture_default_str();
  cmd->add_option("--step", args->step, "Output step in seconds")->capture_default_str();
  cmd->add_option("--constants", args->constants, "Constants set: egm96, wgs84, wgs72, poliastro")
      ->capture_default_str();
  cmd->add_option("--mu", args->mu, "Override the gravitational parameter (m^3/s^2)");
  cmd->add_option("--radius", args->radius, "Override the Earth's radius (m)");
  cmd->add_option("--j2", args->j2, "Override J2");
  cmd->add_option("--rtol", args->rtol, "CVODE relative tolerance (absolute tolerances scale with it)")
      ->capture_default_str();
  // SGP4 has its own model and constants (WGS72): the numerical integration's options do not apply.
  for (const char* numerical : {"--force-model", "--constants", "--mu", "--radius", "--j2", "--rtol"}) {
    tle->excludes(numerical);
    line1->excludes(numerical);
  }
  return [args] { return run_propagate(*args); };
}

}  // namespace cambench::cli
