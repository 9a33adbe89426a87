/* libFuzzer harness: texture creation from arbitrary sizes, channel counts,
 * wraps, level counts and float bit patterns, then its decomposition,
 * reconstruction and compression. Any input must give a clean status; a
 * texture accepted (so every texel finite) must reconstruct to finite
 * values. */
#include "fuzz_util.h"
#include "wavetex.h"

#include <math.h>
#include <stdlib.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_bytes b = { data, size };
    const size_t w = (size_t)fuzz_range(&b, 1, 48), h = (size_t)fuzz_range(&b, 1, 48);
    const int ch = (int)fuzz_range(&b, 0, 5);   /* 0 and 5 must be refused */
    wt_texture_params tp;
    wt_texture *t = NULL;
    wt_texture_info info;
    wt_compress_params cp;
    float *px, *out;
    size_t i, n = w * h * (size_t)(ch > 0 ? ch : 1);
    const int raw = fuzz_u8(&b) & 1;   /* bit patterns, or finite values up to 1e38 */
    wt_texture_params_defaults(&tp);
    tp.wrap = (wt_wrap)fuzz_range(&b, 0, 4);   /* 4 must be refused */
    tp.levels = (int)fuzz_range(&b, -2, 8);
    if (tp.levels == -2)
        tp.levels = WT_LEVELS_MAX;
    tp.project = fuzz_u8(&b) & 1;
    px = malloc(n * sizeof *px);
    out = malloc(n * sizeof *out);
    if (!px || !out) {
        free(px);
        free(out);
        return 0;
    }
    for (i = 0; i < n; i++)
        px[i] = raw ? fuzz_float_bits(&b) : (float)fuzz_unit(&b, -1e38, 1e38);
    if (wt_texture_create(NULL, px, w, h, ch, &tp, &t) == WT_OK) {
        if (wt_texture_get_info(t, &info) == WT_OK) {
            if (wt_texture_reconstruct(t, out) == WT_OK)
                for (i = 0; i < n; i++)
                    if (!isfinite(out[i]))
                        abort();   /* finite texels must reconstruct finite */
            wt_compress_params_defaults(&cp);
            cp.mode = (wt_compress_mode)fuzz_range(&b, 0, 4);
            cp.keep_count = (size_t)fuzz_range(&b, 0, 4096);
            cp.keep_fraction = fuzz_double_bits(&b);
            cp.threshold = fuzz_double_bits(&b);
            if (wt_texture_compress(NULL, t, &cp, NULL) == WT_OK &&
                wt_texture_reconstruct(t, out) == WT_OK)
                for (i = 0; i < n; i++)
                    if (!isfinite(out[i]))
                        abort();
        }
        wt_texture_free(t);
    }
    free(px);
    free(out);
    return 0;
}
