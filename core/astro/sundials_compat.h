// What differs between the SUNDIALS versions cambench builds against: Debian bookworm's 6.4 and 7.x,
// whose context takes a communicator (SUN_COMM_NULL without MPI) and whose errors go to handlers
// on the context instead of a per-solver function.
#pragma once

#include <sundials/sundials_config.h>
#include <sundials/sundials_context.h>

namespace cambench::detail {

inline int create_sundials_context(SUNContext* ctx) {
#if SUNDIALS_VERSION_MAJOR >= 7
  return SUNContext_Create(SUN_COMM_NULL, ctx);
#else
  return SUNContext_Create(nullptr, ctx);
#endif
}

}  // namespace cambench::detail
