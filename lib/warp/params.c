/* The warp's parameters: their defaults and the quality knob, tol, which
 * sets the detailed settings of both filter constructions (each still
 * overridable after it). */
#include "texture/pyramid.h"
#include "wavetex.h"

#include <math.h>
#include <string.h>

void wt_warp_params_defaults(wt_warp_params *params)
{
    if (!params)
        return;
    memset(params, 0, sizeof *params);
    params->method = WT_METHOD_INTERP;
    params->model = WT_MODEL_TEXEL;
    params->aniso_levels = 6;
    params->interp_shear = WT_SHEAR_MAX;
    params->max_depth = 8;
    params->horizon_periods = 4;
    params->max_aniso = 8;
    params->backend = WT_BACKEND_CPU;
    params->threads = 0;
    params->tile_pixels = 0;
    params->merge_precision = WT_PRECISION_DOUBLE;
    wt_warp_params_set_tol(params, 1e-3);
}

void wt_warp_params_set_tol(wt_warp_params *params, double tol)
{
    if (!params)
        return;
    params->tol = tol;
    params->refine_tol = tol;
    /* Dropped filter coefficients then cost an order below the refinement. */
    params->filter_threshold = tol / 10;
    /* Truncation of rho's representation: the paper's three levels around
     * the default, one fewer for coarse work, one more for fine. */
    params->patch_levels = tol > 3e-3 ? 2 : tol > 3e-4 ? 3 : 4;
    /* interp: the interpolation error of a smooth filter falls like h^6 in
     * the lattice step h, so the step for a tolerance goes like tol^(1/6);
     * one filter scale at 1e-3, where the worst scene measured reaches 63 dB
     * against `direct` (docs/performance.md); at most 2.2 (tol 0.113 and
     * above: about 45 dB on the scenes of docs/trade.md). Details are kept
     * an order below the tolerance. A signed prefilter holds both tighter
     * (wt_scene_init). */
    params->interp_alpha = fmin(2.2, pow(tol * 1e3, 1.0 / 6.0));
    params->detail_tol = tol / 10;
}
