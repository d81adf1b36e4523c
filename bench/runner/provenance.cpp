#include "provenance.h"

#include <unistd.h>

#include <ctime>

#include "cambench/astro/build_info.h"

namespace cambench {

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

std::string host_name() {
  char buffer[256] = {};
  if (gethostname(buffer, sizeof buffer - 1) != 0) return "unknown";
  return buffer;
}

nlohmann::ordered_json provenance_record(const std::string& schema, const BuildInfo& build,
                                         const std::string& command_line) {
  nlohmann::ordered_json j;
  j["schema"] = schema;
  j["cambench"] = {{"version", build.version}, {"git_commit", build.commit}};
  j["build"] = {{"compiler", build.compiler}, {"build_type", build.build_type}, {"flags", build.flags}};
  nlohmann::ordered_json libs = nlohmann::ordered_json::object();
  for (const auto& [name, version] : library_versions()) libs[name] = version;
  libs["nlohmann_json"] = std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." +
                          std::to_string(NLOHMANN_JSON_VERSION_MINOR) + "." +
                          std::to_string(NLOHMANN_JSON_VERSION_PATCH);
  j["libraries"] = std::move(libs);
  j["command_line"] = command_line;
  return j;
}

void stamp_provenance(nlohmann::ordered_json* record) {
  (*record)["host"] = host_name();
  (*record)["date_utc"] = utc_now();
}

}  // namespace cambench
