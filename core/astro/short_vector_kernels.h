// Private: faster N_Vector kernels for CVODE's short serial state vectors (6 to a few hundred entries).
//
// Profiling (callgrind, docs/propagation.md) showed a one-object propagation spending most of its time
// in the generic serial kernels' dispatch, not in the force model: CVODE calls N_VLinearSum about q^2/2
// times per step. These plain loops give bitwise the same results as NVECTOR_SERIAL's (tested) and
// halve the instruction count of a step.
#pragma once

#include <sundials/sundials_nvector.h>

namespace cambench::detail {

// Replaces the hot operations of a serial N_Vector (and of every vector later cloned from it).
void use_short_vector_kernels(N_Vector serial_vector);

// Replaces the weighted RMS norm of a serial N_Vector whose length is a multiple of 6 by the largest
// weighted RMS norm of its 6-entry blocks (PropagatorOptions::ErrorNorm::kWorstObject).
void use_worst_block_norm(N_Vector serial_vector);

}  // namespace cambench::detail
