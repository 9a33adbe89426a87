/* libFuzzer harness: wt_warp with arbitrary parameters on small textures.
 * Finite input must give finite output or a clean error status. Ranges are
 * bounded so one input runs in milliseconds: outputs up to 6 x 6, filter
 * radii up to 6, tolerances down to 1e-4, the C path with one thread. */
#include "fuzz_util.h"
#include "wavetex.h"

#include <math.h>
#include <stdlib.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* While fuzzing, the direct methods' cost is bounded (below): one output
 * pixel, and direct-d6 only where the footprint's box holds at most
 * D6_MAX_TEXELS. WAVETEX_FUZZ_UNBOUNDED=1 lifts both, so that an input
 * saved before them replays as it was found (scripts/fuzz.sh sets it for
 * tests/fuzz/crashes/). */
#define D6_MAX_TEXELS 1024
static int unbounded;

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    unbounded = getenv("WAVETEX_FUZZ_UNBOUNDED") != NULL;
    return 0;
}

/* The warp; finite input (all of it is) must give finite output. */
static wt_status warp_finite(const wt_texture *t, int ch, const wt_mapping *map,
                             const wt_prefilter *f, size_t ow, size_t oh, const wt_warp_params *p,
                             float *out, wt_warp_stats *st)
{
    size_t i, n = ow * oh * (size_t)ch;
    wt_status s = wt_warp(NULL, t, map, f, ow, oh, p, out, st);
    if (s == WT_OK)
        for (i = 0; i < n; i++)
            if (!isfinite(out[i]))
                abort();
    return s;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_bytes b = { data, size };
    const size_t w = (size_t)fuzz_range(&b, 1, 16), h = (size_t)fuzz_range(&b, 1, 16);
    const int ch = (int)fuzz_range(&b, 1, 4);
    size_t ow = (size_t)fuzz_range(&b, 1, 6), oh = (size_t)fuzz_range(&b, 1, 6);
    float px[16 * 16 * 4], out[6 * 6 * 4];
    double hm[9];
    wt_texture_params tp;
    wt_texture *t = NULL;
    wt_mapping map;
    wt_prefilter f;
    wt_warp_params p;
    size_t i;
    int c, raw;
    for (i = 0; i < w * h * (size_t)ch; i++)
        px[i] = (float)fuzz_unit(&b, -4, 4);
    wt_texture_params_defaults(&tp);
    tp.wrap = (wt_wrap)fuzz_range(&b, 0, 3);
    if (wt_texture_create(NULL, px, w, h, ch, &tp, &t) != WT_OK)
        return 0;
    /* a homography of moderate entries (some perspective), or any doubles */
    raw = fuzz_u8(&b) & 1;
    if (raw) {
        for (i = 0; i < 9; i++)
            hm[i] = fuzz_double_bits(&b);
    } else {
        for (i = 0; i < 9; i++)
            hm[i] = fuzz_unit(&b, -2, 2);
        hm[8] = fuzz_unit(&b, 0.05, 2);
    }
    if (wt_mapping_homography(NULL, hm, &map) != WT_OK) {
        wt_texture_free(t);
        return 0;
    }
    wt_prefilter_defaults(&f, (wt_filter_kind)fuzz_range(&b, 0, 6));
    if (fuzz_u8(&b) & 1) {
        f.sigma = fuzz_unit(&b, 0.05, 3);
        f.radius = fuzz_unit(&b, 0.1, 6);
    }
    wt_warp_params_defaults(&p);
    wt_warp_params_set_tol(&p, pow(10, -fuzz_unit(&b, 1, 4)));
    p.method = (wt_method)fuzz_range(&b, 0, 6);
    /* The direct methods are the references: their cost is the footprint's
     * texel count, which any-double homographies make millions (docs/
     * reliability.md, bounded work); they get the moderate ones only. */
    if (raw && (p.method == WT_METHOD_DIRECT || p.method == WT_METHOD_DIRECT_D6))
        p.method = WT_METHOD_INTERP;
    /* Each direct pixel is its own sum, and the homography puts any centre
     * at (0.5, 0.5), so they get one output pixel: more only repeat it. */
    if (!unbounded && (p.method == WT_METHOD_DIRECT || p.method == WT_METHOD_DIRECT_D6))
        ow = oh = 1;
    p.backend = WT_BACKEND_CPU;
    p.threads = 1;
    for (c = 0; c < 4; c++) {
        p.border[c] = (float)fuzz_unit(&b, -4, 4);
        p.background[c] = (float)fuzz_unit(&b, -4, 4);
    }
    p.max_depth = (int)fuzz_range(&b, 0, 6);
    /* direct-d6 integrates at 64 or more points a texel of the footprint's
     * box, which can hold 250 000 texels even so (long and thin along a
     * horizon): seconds under ASan. The texel-centre sum over the same box
     * (direct, a point a texel) runs first; d6 where it held at most
     * D6_MAX_TEXELS, or failed (d6 then fails as early). */
    if (p.method == WT_METHOD_DIRECT_D6) {
        wt_warp_stats st;
        wt_status s;
        p.method = WT_METHOD_DIRECT;
        s = warp_finite(t, ch, &map, &f, ow, oh, &p, out, &st);
        p.method = WT_METHOD_DIRECT_D6;
        if (unbounded || s != WT_OK || st.texels_max <= D6_MAX_TEXELS)
            warp_finite(t, ch, &map, &f, ow, oh, &p, out, NULL);
    } else
        warp_finite(t, ch, &map, &f, ow, oh, &p, out, NULL);
    wt_texture_free(t);
    return 0;
}
