/* A template drag law: Wen & Yu (1966), written against pellet's drag ABI only.
 * Fhat = (1 + 0.15 Re^0.687) eps^-3.65, with C_D = 0.44 from Re = 1000 on (docs/fluid.md).
 * Replace the formula in pellet_drag_evaluate and the name; keep the three symbols. */
#include <math.h>
#include <pellet/fluid/drag_abi.h>

uint32_t pellet_drag_abi_version(void) { return PELLET_DRAG_ABI_VERSION; }

const char* pellet_drag_name(void) { return "example_wen_yu"; }

void pellet_drag_evaluate(const pellet_drag_batch* b)
{
    for (size_t k = 0; k < b->n; ++k) {
        const double re = b->reynolds[k];
        const double isolated = re < 1000.0 ? 1.0 + 0.15 * pow(re, 0.687) : 0.44 * re / 24.0;
        b->fhat[k] = isolated * pow(b->void_fraction[k], -3.65);
    }
}
