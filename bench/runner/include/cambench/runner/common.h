// What `run`, `train` and `reproduce` share: the error for input that cannot run, the record of how
// this binary was built, and the environment a preset with `--env` overrides gives.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "cambench/env/environment.h"

namespace cambench {

// Input that cannot run (an unknown policy or key, bad seeds, an output folder of another run): the
// command line exits 2 with the message. Other failures (unreadable files, I/O) are other exceptions.
class UsageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// How this binary was built, for provenance records.
struct BuildInfo {
  std::string version, commit, compiler, build_type, flags;
};

// Sets each key=value on `options` (Options::set, which throws std::invalid_argument naming the key),
// then checks them (Options::IsValid); what is wrong is a UsageError naming `option` (--env, --param).
// A key given twice is refused rather than the last one silently winning.
template <class Options>
void apply_overrides(const std::vector<std::pair<std::string, std::string>>& overrides,
                     const std::string& option, Options* options) {
  for (std::size_t k = 0; k < overrides.size(); ++k) {
    const auto& [key, value] = overrides[k];
    for (std::size_t j = 0; j < k; ++j) {
      if (overrides[j].first == key)
        throw UsageError(option + ": '" + key + "' is given twice ('" + overrides[j].second + "' and '" +
                         value + "'): give each key once");
    }
    try {
      options->set(key, value);
    } catch (const std::invalid_argument& e) {
      throw UsageError(option + ": " + e.what());
    }
  }
  std::string why;
  if (!options->IsValid(&why)) throw UsageError(option + ": " + why);
}

// The most threads a job runs on.
inline constexpr int kMaxJobThreads = 256;

// What a command that plays episodes (run, train) is told besides its own work.
struct JobOptions {
  std::string preset = "paper";
  std::vector<std::pair<std::string, std::string>> environment;  // --env key=value, in order
  // Relative paths (banks, outputs, plug-ins, policies' files) are in this folder; empty: the working
  // directory. They are recorded as written.
  std::string base_dir;
  int threads = 1;       // run: episodes at once; train: sweep points at once
  bool timings = true;   // false: the wall-time columns left empty, so that the files are byte-reproducible
  bool progress = true;  // on stderr
  std::string command_line;
  BuildInfo build;

  // threads in 1..kMaxJobThreads; the error names the command-line option.
  bool IsValid(std::string* error) const;

  // A path as the job reads it: relative ones are in base_dir.
  std::filesystem::path path(const std::string& given) const {
    const std::filesystem::path p(given);
    return base_dir.empty() || p.is_absolute() ? p : std::filesystem::path(base_dir) / p;
  }
};

// A preset with `--env` overrides applied, checked; throws UsageError naming --preset or --env.
EnvironmentOptions environment_options(const std::string& preset,
                                       const std::vector<std::pair<std::string, std::string>>& overrides);

}  // namespace cambench
