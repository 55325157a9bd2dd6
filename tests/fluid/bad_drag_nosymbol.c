/* A drag library that forgot its evaluate function. */
#include "pellet/fluid/drag_abi.h"
uint32_t pellet_drag_abi_version(void) { return PELLET_DRAG_ABI_VERSION; }
const char* pellet_drag_name(void) { return "incomplete"; }
