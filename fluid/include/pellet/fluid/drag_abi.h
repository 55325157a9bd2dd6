/* pellet drag-law ABI, version 1: the C interface a user's drag law exports from a shared
 * library named in a scene ([fluid] drag_library). Conventions (docs/fluid.md, "Drag laws"):
 *   eps  fluid volume fraction at the particle
 *   Re   = rho_f d eps |u_f - v_p| / mu   (superficial, diameter based)
 *   Fhat = F_d / (3 pi mu d eps |u_f - v_p|), F_d the drag excluding the -V_p grad p part.
 * A law fills fhat[k] for k < n; it must be a pure function of its inputs. */
#ifndef PELLET_FLUID_DRAG_ABI_H
#define PELLET_FLUID_DRAG_ABI_H

#include <stddef.h>
#include <stdint.h>

#define PELLET_DRAG_ABI_VERSION 1u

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
} pellet_drag_batch;

/* The three symbols a drag library exports. */
typedef uint32_t (*pellet_drag_abi_version_fn)(void);
typedef const char* (*pellet_drag_name_fn)(void);
typedef void (*pellet_drag_evaluate_fn)(const pellet_drag_batch* batch);

#define PELLET_DRAG_SYMBOL_VERSION "pellet_drag_abi_version"
#define PELLET_DRAG_SYMBOL_NAME "pellet_drag_name"
#define PELLET_DRAG_SYMBOL_EVALUATE "pellet_drag_evaluate"

#ifdef __cplusplus
}
#endif

#endif
