/* A drag library built for another ABI version: pellet must refuse it before any step. */
#include "pellet/fluid/drag_abi.h"
uint32_t pellet_drag_abi_version(void) { return 999u; }
const char* pellet_drag_name(void) { return "from_the_future"; }
void pellet_drag_evaluate(const pellet_drag_batch* b) { (void)b; }
