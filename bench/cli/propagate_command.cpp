#include "propagate_command.h"

#include <cmath>
#include <iostream>
#include <memory>
#include <string>

#include "cambench/core/constants.h"
#include "cambench/core/force_model.h"
#include "cambench/core/format.h"
#include "cambench/core/propagator.h"
#include "cli_common.h"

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
};

int run_propagate(const PropagateArgs& args) {
  const std::vector<double> x = parse_number_list(args.state, "--state", {"x", "y", "z", "vx", "vy", "vz"});
  const double duration_s = parse_number(args.duration, "--duration");
  const double step_s = parse_number(args.step, "--step");
  if (!(step_s > 0.0)) throw UsageError("--step: must be positive, got " + args.step);
  if (std::abs(duration_s) / step_s > 1e7)
    throw UsageError("--step: more than 1e7 output rows; use a larger step");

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

  // Output rows at 0, step, 2 step, ... and exactly at the duration (either sign).
  std::vector<double> grid;
  const double sign = duration_s < 0.0 ? -1.0 : 1.0;
  for (long k = 1; static_cast<double>(k) * step_s < std::abs(duration_s); ++k) {
    grid.push_back(sign * static_cast<double>(k) * step_s);
  }
  if (duration_s != 0.0) grid.push_back(duration_s);

  // The CSV is built in memory and written only on success, so a failure leaves no partial table.
  std::string csv = "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps\n";
  const auto append = [&csv](double t, const CartesianState& s) {
    csv += format_double(t);
    for (int k = 0; k < 3; ++k) csv += "," + format_double(s.position_m[k]);
    for (int k = 0; k < 3; ++k) csv += "," + format_double(s.velocity_mps[k]);
    csv += "\n";
  };
  append(0.0, start);
  Propagator propagator(*model, 0.0, {start}, options);
  propagator.sample(grid, [&](double t, const std::vector<CartesianState>& s) { append(t, s[0]); });
  std::cout << csv;
  return kExitOk;  // main checks that the output was written
}

}  // namespace

std::function<int()> add_propagate_command(CLI::App& app) {
  auto args = std::make_shared<PropagateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "propagate",
      "Propagate one object from a Cartesian state; CSV t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps on stdout");
  cmd->add_option("--state", args->state, "Initial inertial state x,y,z,vx,vy,vz (m, m/s)")->required();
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
  return [args] { return run_propagate(*args); };
}

}  // namespace cambench::cli
