/* A drag library of ABI version 1 (no constants, a batch without them): pellet still loads it.
 * Fhat = 1 / eps, a stand-in whose values a test can check. */
#include "pellet/fluid/drag_abi.h"
uint32_t pellet_drag_abi_version(void) { return 1u; }
const char* pellet_drag_name(void) { return "version_one"; }
void pellet_drag_evaluate(const pellet_drag_batch* b)
{
    for (size_t k = 0; k < b->n; ++k) b->fhat[k] = 1.0 / b->void_fraction[k];
}
