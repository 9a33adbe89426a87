/*
 * layout.c: the size and field offsets of every struct that warp_plane.py
 * mirrors with ctypes, from the installed header, on one line of
 * NAME=VALUE words. `make examples-check` passes that line to warp_plane.py
 * in WAVETEX_EXAMPLE_LAYOUT, which asserts that its ctypes.Structure
 * declarations agree, field by field.
 */
#include <wavetex.h>

#include <stddef.h>
#include <stdio.h>

#define SIZE(type) printf(" " #type ".sizeof=%zu", sizeof(type))
#define FIELD(type, field) printf(" " #type "." #field "=%zu", offsetof(type, field))

int main(void)
{
    printf("enum.sizeof=%zu", sizeof(wt_method));

    SIZE(wt_mapping);
    FIELD(wt_mapping, h);
    FIELD(wt_mapping, hinv);
    FIELD(wt_mapping, det);
    FIELD(wt_mapping, forward);
    FIELD(wt_mapping, jacobian_det);
    FIELD(wt_mapping, inverse);
    FIELD(wt_mapping, user);

    SIZE(wt_prefilter);
    FIELD(wt_prefilter, kind);
    FIELD(wt_prefilter, sigma);
    FIELD(wt_prefilter, radius);
    FIELD(wt_prefilter, eval);
    FIELD(wt_prefilter, user);
    FIELD(wt_prefilter, reserved);

    SIZE(wt_warp_params);
    FIELD(wt_warp_params, method);
    FIELD(wt_warp_params, background);
    FIELD(wt_warp_params, border);
    FIELD(wt_warp_params, tol);
    FIELD(wt_warp_params, refine_tol);
    FIELD(wt_warp_params, patch_levels);
    FIELD(wt_warp_params, filter_threshold);
    FIELD(wt_warp_params, max_depth);
    FIELD(wt_warp_params, model);
    FIELD(wt_warp_params, interp_alpha);
    FIELD(wt_warp_params, aniso_levels);
    FIELD(wt_warp_params, interp_shear);
    FIELD(wt_warp_params, detail_tol);
    FIELD(wt_warp_params, error_map);
    FIELD(wt_warp_params, interp_device);
    FIELD(wt_warp_params, max_aniso);
    FIELD(wt_warp_params, horizon_periods);
    FIELD(wt_warp_params, progress);
    FIELD(wt_warp_params, progress_user);
    FIELD(wt_warp_params, backend);
    FIELD(wt_warp_params, threads);
    FIELD(wt_warp_params, tile_pixels);
    FIELD(wt_warp_params, merge_precision);
    FIELD(wt_warp_params, reserved);
    printf("\n");
    return 0;
}
