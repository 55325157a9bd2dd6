#pragma once
// Faster reductions for SUNDIALS serial vectors. N_VDotProd_Serial and N_VWSqrSumLocal_Serial sum
// in one running total, so every addition waits for the last: on the 3D model they took a third
// of the run. These keep eight partial sums (one SIMD register), which changes the rounding of
// the sums, not their meaning. Vectors cloned from one set up here inherit the operations.
#include <nvector/nvector_serial.h>

namespace pellet::fluid {

void useFastReductions(N_Vector v);

} // namespace pellet::fluid
