// Policy plug-ins (design §13): a shared library that registers policies through one `extern "C"`
// entry, loaded with `cambench run --plugin PATH`. The entry carries an ABI version and the sizes of
// the types a policy exchanges with the host, so that a plug-in built against other headers or other
// compiler settings is refused with a clear message instead of misbehaving.
//
//   #include "cambench/policies/plugin.h"
//   void register_my_policies(cambench::PolicyRegistry& registry) { registry.add({...}); }
//   CAMBENCH_PLUGIN("my-plugin", register_my_policies)
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

#include "cambench/base/error.h"
#include "cambench/policies/registry.h"

namespace cambench {

// Raised when the interface between host and plug-ins changes incompatibly.
inline constexpr std::uint32_t kPluginAbiVersion = 3;  // 2: PolicyInfo::describe; 3: file parameters

struct PluginEntry {
  std::uint32_t abi_version;
  std::uint32_t entry_size;  // sizeof(PluginEntry)
  // Sizes of the exchanged types as the plug-in saw them (headers, Eigen alignment, standard library).
  std::uint32_t observation_size, action_size, episode_info_size, policy_info_size;
  const char* name;
  void (*register_policies)(PolicyRegistry& registry);
};

class PluginError : public Error {
 public:
  using Error::Error;
};

// Opens the library (kept loaded for the life of the process), checks its entry and lets it register
// its policies. Throws PluginError naming the file and what is wrong.
void load_plugin(const std::string& path, PolicyRegistry& registry);

}  // namespace cambench

// The plug-in's one entry point.
#define CAMBENCH_PLUGIN(NAME, REGISTER)                                                                      \
  extern "C" __attribute__((visibility("default"))) const ::cambench::PluginEntry* cambench_plugin_entry() { \
    static const ::cambench::PluginEntry entry{::cambench::kPluginAbiVersion,                                \
                                               sizeof(::cambench::PluginEntry),                              \
                                               sizeof(::cambench::Observation),                              \
                                               sizeof(::cambench::Action),                                   \
                                               sizeof(::cambench::EpisodeInfo),                              \
                                               sizeof(::cambench::PolicyInfo),                               \
                                               NAME,                                                         \
                                               REGISTER};                                                    \
    return &entry;                                                                                           \
  }
