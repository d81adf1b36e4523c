#include "cambench/policies/plugin.h"

#include <dlfcn.h>

namespace cambench {

namespace {

void check_size(const std::string& path, const char* what, std::uint32_t theirs, std::size_t ours) {
  if (theirs != ours) {
    throw PluginError(path + ": sizeof(" + what + ") is " + std::to_string(theirs) + " in the plug-in, " +
                      std::to_string(ours) +
                      " here: rebuild it against this cambench's headers with the same compiler options");
  }
}

}  // namespace

void load_plugin(const std::string& path, PolicyRegistry& registry) {
  // RTLD_LOCAL: a plug-in's own copies of cambench's code stay its own.
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) throw PluginError(path + ": cannot be loaded: " + dlerror());
  using EntryFunction = const PluginEntry* (*)();
  auto entry_function = reinterpret_cast<EntryFunction>(dlsym(handle, "cambench_plugin_entry"));
  if (!entry_function) {
    dlclose(handle);
    throw PluginError(path + ": not a cambench plug-in (no cambench_plugin_entry; use CAMBENCH_PLUGIN)");
  }
  const PluginEntry* entry = entry_function();
  if (!entry || entry->abi_version != kPluginAbiVersion) {
    const std::string theirs = entry ? std::to_string(entry->abi_version) : "none";
    dlclose(handle);
    throw PluginError(path + ": plug-in ABI version " + theirs + ", this cambench has " +
                      std::to_string(kPluginAbiVersion) + ": rebuild the plug-in");
  }
  try {
    check_size(path, "PluginEntry", entry->entry_size, sizeof(PluginEntry));
    check_size(path, "Observation", entry->observation_size, sizeof(Observation));
    check_size(path, "Action", entry->action_size, sizeof(Action));
    check_size(path, "EpisodeInfo", entry->episode_info_size, sizeof(EpisodeInfo));
    check_size(path, "PolicyInfo", entry->policy_info_size, sizeof(PolicyInfo));
    if (!entry->register_policies) throw PluginError(path + ": the plug-in registers nothing");
    entry->register_policies(registry);
  } catch (const std::invalid_argument& e) {
    throw PluginError(path + ": " + e.what());  // e.g. a policy name already registered
  } catch (...) {
    dlclose(handle);
    throw;
  }
  // Not closed: the registered factories and the policies they make live in the library.
}

}  // namespace cambench
