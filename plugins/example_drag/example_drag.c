/* A template drag law: Wen & Yu (1966), written against pellet's drag ABI only.
 * Fhat = (1 + 0.15 Re^0.687) eps^-n, with C_D = 0.44 from Re = 1000 on (docs/fluid.md); the
 * exponent n (3.65, Wen & Yu's) is a constant a scene may set: [fluid] drag_library_constants.
 * Replace the formula in pellet_drag_evaluate, the name and the constants; keep the symbols. */
#include <math.h>
#include <pellet/fluid/drag_abi.h>

uint32_t pellet_drag_abi_version(void) { return PELLET_DRAG_ABI_VERSION; }

const char* pellet_drag_name(void) { return "example_wen_yu"; }

static const pellet_drag_constant kConstants[] = {
    {"exponent", "n of the void-fraction correction eps^-n (Wen & Yu 1966: 3.65)", 3.65, 1.0, 6.0}};

const pellet_drag_constant* pellet_drag_constants(size_t* count)
{
    *count = sizeof kConstants / sizeof kConstants[0];
    return kConstants;
}

void pellet_drag_evaluate(const pellet_drag_batch* b)
{
    const double exponent = b->constants[0];
    for (size_t k = 0; k < b->n; ++k) {
        const double re = b->reynolds[k];
        const double isolated = re < 1000.0 ? 1.0 + 0.15 * pow(re, 0.687) : 0.44 * re / 24.0;
        b->fhat[k] = isolated * pow(b->void_fraction[k], -exponent);
    }
}
