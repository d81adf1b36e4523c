// What the runner and the trainer record in provenance besides the build: the host and the date.
// (Their file input and output is cambench/core/files.h.)
#pragma once

#include <string>

namespace cambench {

std::string utc_now();  // 2026-12-13T01:02:03Z
std::string host_name();

}  // namespace cambench
