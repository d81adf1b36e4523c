#include "pc_command.h"

#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cambench/base/format.h"
#include "cambench/base/spec_string.h"
#include "cambench/conjunction/collision_probability.h"
#include "cambench/scenarios/cdm.h"
#include "cli_common.h"

namespace cambench::cli {
namespace {

struct PcArgs {
  std::vector<std::string> cdm_files;
  std::string hbr;
  std::string encounter_plane;
  std::vector<std::string> methods;
  std::string samples = "10000000";
  std::string seed = "1";
};

// One conjunction to evaluate: its encounter (the plane, and from a CDM what the check of the combined
// covariance found) and, from a CDM, the states for chen-bai.
struct Conjunction {
  std::string source;
  Encounter encounter;
  std::optional<Cdm> cdm;
};

// chen-bai takes the states of a CDM with Space Navigator's sigmas (N, T, W) as the square roots of
// the RTN diagonal (R, T, N); the pair's hard-body radius is carried as the first object's.
std::optional<ChenBaiInput> chen_bai_input(const Conjunction& c) {
  if (!c.cdm) return std::nullopt;
  const CdmObject& a = c.cdm->objects[0];
  const CdmObject& b = c.cdm->objects[1];
  const auto sigmas = [](const CdmObject& o) {
    return Vec3(o.covariance_rtn.diagonal().head<3>().cwiseSqrt());
  };
  return ChenBaiInput{a.state, sigmas(a), c.encounter.plane.hbr_m, b.state, sigmas(b), 0.0};
}

int run_pc(const PcArgs& args) {
  const bool from_cdm = !args.cdm_files.empty();
  if (from_cdm == !args.encounter_plane.empty()) {
    throw UsageError("give either --cdm FILE... or --encounter-plane xm,ym,sx,sy,R");
  }
  if (!from_cdm && !args.hbr.empty())
    throw UsageError("--hbr goes with --cdm; the encounter plane carries R");
  std::vector<PcMethod> methods;
  for (const std::string& m : args.methods.empty() ? std::vector<std::string>{"circle"} : args.methods) {
    try {
      methods.push_back(pc_method_by_name(m));
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--method: ") + e.what());
    }
  }
  MonteCarloOptions mc;
  mc.samples = parse_whole_number(args.samples, "--samples");
  mc.seed = parse_seed(args.seed);
  if (std::string why; !mc.IsValid(&why)) throw UsageError("monte-carlo " + why);
  std::optional<double> hbr_override;
  if (!args.hbr.empty()) {
    hbr_override = parse_number(args.hbr, "--hbr");
    if (!(*hbr_override > 0.0)) throw UsageError("--hbr: must be positive");
  }

  std::vector<Conjunction> conjunctions;
  if (from_cdm) {
    for (const std::string& file : args.cdm_files) {
      Cdm cdm = read_cdm_file(file);  // CdmError: a failure naming file, line and key
      const std::optional<double> hbr = cdm.hbr_m(hbr_override);
      if (!hbr)
        throw UsageError(file + ": no hard-body radius (no HBR key, no COMMENT HBR line): give --hbr");
      Encounter e = encounter_from_cdm(cdm, *hbr);
      conjunctions.push_back({file, std::move(e), std::move(cdm)});
    }
  } else {
    const std::vector<double> v =
        parse_number_list(args.encounter_plane, "--encounter-plane", {"xm", "ym", "sx", "sy", "R"});
    if (!(v[2] > 0.0 && v[3] > 0.0)) throw UsageError("--encounter-plane: sigmas must be positive");
    if (!(v[4] > 0.0)) throw UsageError("--encounter-plane: R must be positive");
    Encounter e;
    e.plane = EncounterPlane::from_sigmas(v[0], v[1], v[2], v[3], v[4]);
    conjunctions.push_back({"encounter-plane", std::move(e), {}});
  }

  // Built in memory and written only when every conjunction could be evaluated.
  std::string csv = "source,method,hbr_m,miss_m,pc,status\n";
  for (const Conjunction& c : conjunctions) {
    const std::optional<ChenBaiInput> chen_bai = chen_bai_input(c);
    for (const PcMethod method : methods) {
      const PcResult r = evaluate_pc(method, c.encounter, chen_bai ? &*chen_bai : nullptr, mc);
      const std::string name(to_string(method));
      if (!r.message.empty()) {
        std::cerr << "cambench pc: " << c.source << ": " << name << ": " << r.message;
        if (!chen_bai && method == PcMethod::kChenBai) std::cerr << ": give --cdm";
        std::cerr << "\n";
      }
      csv += csv_field(c.source) + "," + name + "," + format_double(c.encounter.plane.hbr_m) + "," +
             format_double(c.encounter.plane.miss_m()) + "," + format_double(r.pc) + "," +
             std::string(to_string(r.status)) + "\n";
    }
  }
  std::cout << csv;
  return kExitOk;  // main checks that the output was written
}

}  // namespace

std::function<int()> add_pc_command(CLI::App& app) {
  auto args = std::make_shared<PcArgs>();
  CLI::App* cmd = app.add_subcommand(
      "pc",
      "Collision probability of CDMs or of an encounter plane; CSV source,method,hbr_m,miss_m,pc,status");
  cmd->add_option("--cdm", args->cdm_files, "CCSDS CDM (KVN, v1.0 or v2.0); several allowed");
  cmd->add_option("--hbr", args->hbr, "Hard-body radius in m (overrides the CDM's HBR)");
  cmd->add_option("--encounter-plane", args->encounter_plane,
                  "Miss xm,ym and sigmas sx,sy along the same axes, radius R (m)");
  cmd->add_option("--method", args->methods, join_names(pc_method_names()) + " (default circle); repeatable");
  cmd->add_option("--samples", args->samples, "monte-carlo samples")->capture_default_str();
  cmd->add_option("--seed", args->seed, "monte-carlo seed")->capture_default_str();
  return [args] { return run_pc(*args); };
}

}  // namespace cambench::cli
