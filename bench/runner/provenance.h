// The provenance every record of run, train and reproduce carries (design §11): cambench's version and
// commit, the build, the libraries, the command line, then what the record adds, then host and date.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "cambench/runner/common.h"

namespace cambench {

std::string utc_now();  // 2026-12-13T01:02:03Z
std::string host_name();

// {"schema": schema, "cambench": {...}, "build": {...}, "libraries": {...}, "command_line": ...}; a
// record adds its own fields, then stamp_provenance.
nlohmann::ordered_json provenance_record(const std::string& schema, const BuildInfo& build,
                                         const std::string& command_line);
// Appends "host" and "date_utc".
void stamp_provenance(nlohmann::ordered_json* record);

}  // namespace cambench
