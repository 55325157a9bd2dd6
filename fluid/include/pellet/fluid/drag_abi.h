/* pellet drag-law ABI, version 2: the C interface a user's drag law exports from a shared
 * library named in a scene ([fluid] drag_library). Conventions (docs/fluid.md, "Drag laws"):
 *   eps  fluid volume fraction at the particle
 *   Re   = rho_f d eps |u_f - v_p| / mu   (superficial, diameter based)
 *   Fhat = F_d / (3 pi mu d eps |u_f - v_p|), F_d the drag excluding the -V_p grad p part.
 * A law fills fhat[k] for k < n; it must be a pure function of its inputs and its constants.
 * Version 2 adds the law's constants: a library may export pellet_drag_constants, declaring
 * dimensionless constants with their values and ranges; a scene sets them in that order
 * ([fluid] drag_library_constants) and the law reads them from batch->constants. Libraries of
 * version 1 (no constants) still load: the batch only grew at its end. */
#ifndef PELLET_FLUID_DRAG_ABI_H
#define PELLET_FLUID_DRAG_ABI_H

#include <stddef.h>
#include <stdint.h>

#define PELLET_DRAG_ABI_VERSION 2u
#define PELLET_DRAG_ABI_OLDEST_VERSION 1u /* the oldest version this pellet still loads */

#ifdef __cplusplus
extern "C" {
#endif

typedef struct pellet_drag_batch {
    size_t n;
    const double* void_fraction; /* [-], n values */
    const double* reynolds;      /* [-], n values, > 0 */
    const double* diameter;      /* [m], n values */
    double fluid_density;        /* [kg/m^3] */
    double fluid_viscosity;      /* [Pa s] */
    double* fhat;                /* [-], n values written by the law */
    const double* constants;     /* version 2: the law's constants, in the order it declares them */
} pellet_drag_batch;

/* One constant a law declares (version 2): its name (a [fluid] error names it), one line of
 * doc, the law's own value and the range a scene may set. */
typedef struct pellet_drag_constant {
    const char* name;
    const char* doc;
    double fallback, min, max;
} pellet_drag_constant;

/* The three symbols a drag library exports, and the optional fourth (version 2), which returns
 * its constants and sets *count to their number. */
typedef uint32_t (*pellet_drag_abi_version_fn)(void);
typedef const char* (*pellet_drag_name_fn)(void);
typedef void (*pellet_drag_evaluate_fn)(const pellet_drag_batch* batch);
typedef const pellet_drag_constant* (*pellet_drag_constants_fn)(size_t* count);

#define PELLET_DRAG_SYMBOL_VERSION "pellet_drag_abi_version"
#define PELLET_DRAG_SYMBOL_NAME "pellet_drag_name"
#define PELLET_DRAG_SYMBOL_EVALUATE "pellet_drag_evaluate"
#define PELLET_DRAG_SYMBOL_CONSTANTS "pellet_drag_constants"

#ifdef __cplusplus
}
#endif

#endif
