#include "cambench/policies/plugin.h"

#include <dlfcn.h>
#include <elf.h>

#include <cstring>
#include <filesystem>
#include <fstream>

namespace cambench {

namespace {

void check_size(const std::string& path, const char* what, std::uint32_t theirs, std::size_t ours) {
  if (theirs != ours) {
    throw PluginError(path + ": sizeof(" + what + ") is " + std::to_string(theirs) + " in the plug-in, " +
                      std::to_string(ours) +
                      " here: rebuild it against this cambench's headers with the same compiler options");
  }
}

// What dlopen would map, checked first: dlopen of a truncated library dies of SIGBUS when it touches
// a segment past the file's end, and a bare name would be looked up on the library search path
// (`--plugin libm.so.6` loading the system's libm). Returns the absolute path to open.
std::string checked_library_path(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status)) throw PluginError(path + ": cannot be loaded: no such file");
  if (!fs::is_regular_file(status)) throw PluginError(path + ": cannot be loaded: not a regular file");
  const std::uintmax_t size = fs::file_size(path, ec);
  std::ifstream in(path, std::ios::binary);
  Elf64_Ehdr header{};
  if (ec || !in.read(reinterpret_cast<char*>(&header), sizeof header) ||
      std::memcmp(header.e_ident, ELFMAG, SELFMAG) != 0 || header.e_ident[EI_CLASS] != ELFCLASS64 ||
      header.e_type != ET_DYN || header.e_phentsize != sizeof(Elf64_Phdr))
    throw PluginError(path + ": cannot be loaded: not a 64-bit ELF shared library");
  const auto truncated = [&](std::uint64_t end) {
    return PluginError(path + ": cannot be loaded: truncated (its contents end at byte " +
                       std::to_string(end) + ", the file has " + std::to_string(size) + ")");
  };
  const std::uint64_t table_end = header.e_phoff + std::uint64_t{header.e_phnum} * sizeof(Elf64_Phdr);
  if (table_end > size) throw truncated(table_end);
  in.seekg(static_cast<std::streamoff>(header.e_phoff));
  for (int k = 0; k < header.e_phnum; ++k) {
    Elf64_Phdr segment{};
    if (!in.read(reinterpret_cast<char*>(&segment), sizeof segment)) throw truncated(table_end);
    if (segment.p_type == PT_LOAD && segment.p_offset + segment.p_filesz > size)
      throw truncated(segment.p_offset + segment.p_filesz);
  }
  if (header.e_shoff != 0) {
    const std::uint64_t sections_end = header.e_shoff + std::uint64_t{header.e_shnum} * header.e_shentsize;
    if (sections_end > size) throw truncated(sections_end);
  }
  return fs::absolute(path).string();
}

}  // namespace

void load_plugin(const std::string& path, PolicyRegistry& registry) {
  const std::string library = checked_library_path(path);
  // RTLD_LOCAL: a plug-in's own copies of cambench's code stay its own.
  void* handle = dlopen(library.c_str(), RTLD_NOW | RTLD_LOCAL);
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
