/*
 * warp_plane.c: the smallest complete use of libwavetex's C API.
 *
 * A seeded synthetic RGB texture (a 128 x 128 checkerboard of 16-texel
 * squares, each square a colour from a fixed-seed generator) is warped onto
 * a 64 x 64 plane towards the horizon with a gaussian prefilter, twice: by
 * the default method (interp) and by the `direct` ground truth. It prints
 * the PSNR of the first against the second and a CRC-32 of the interp
 * image's float bytes (examples/warp_plane.py computes the same two numbers
 * through ctypes).
 *
 * Exit status 0 only when every call succeeds and the PSNR is above
 * MIN_PSNR_DB; 1 otherwise.
 *
 * Build against an installed library:
 *   cc -std=c99 warp_plane.c -o warp_plane $(pkg-config --cflags --libs wavetex)
 */
#include <wavetex.h>

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

enum { TEX = 128, SQUARE = 16, OUT = 64, CHANNELS = 3 };
#define SEED 12345u

/* The interp method at its default tol (1e-3) is 60-80 dB from `direct` on
 * scenes like this one; 50 dB leaves room for other compilers and CPUs while
 * still failing on any real error (a wrong mapping or filter gives 10-30 dB). */
#define MIN_PSNR_DB 50.0

/* A small linear congruential generator: the same colours everywhere
 * (warp_plane.py uses the same one). */
static double lcg_next(uint32_t *state)
{
    *state = *state * 1664525u + 1013904223u;
    return (double)(*state >> 8) / 16777216.0;
}

static void make_texture(float *px)
{
    enum { N = TEX / SQUARE };
    float colour[N * N][CHANNELS];
    uint32_t state = SEED;
    int i, c, x, y;
    for (i = 0; i < N * N; i++)
        for (c = 0; c < CHANNELS; c++) {
            /* dark and light squares alternate; each has its own tint */
            const int light = ((i % N) + (i / N)) % 2;
            colour[i][c] = (float)((light ? 0.6 : 0.05) + 0.35 * lcg_next(&state));
        }
    for (y = 0; y < TEX; y++)
        for (x = 0; x < TEX; x++)
            for (c = 0; c < CHANNELS; c++)
                px[((size_t)y * TEX + (size_t)x) * CHANNELS + (size_t)c] =
                    colour[(y / SQUARE) * N + x / SQUARE][c];
}

/* CRC-32 (IEEE 802.3, as zlib.crc32) of n bytes. */
static uint32_t crc32_bytes(const void *data, size_t n)
{
    const unsigned char *p = data;
    uint32_t crc = 0xFFFFFFFFu;
    size_t i;
    int k;
    for (i = 0; i < n; i++) {
        crc ^= p[i];
        for (k = 0; k < 8; k++)
            crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
    }
    return crc ^ 0xFFFFFFFFu;
}

/* Prints a failed call with its status and the context's detailed message. */
static int failed(const wt_context *ctx, wt_status st, const char *what)
{
    if (st == WT_OK)
        return 0;
    fprintf(stderr, "warp_plane: %s: %s (%s)%s%s\n", what, wt_status_string(st),
            wt_status_name(st), ctx && *wt_context_errmsg(ctx) ? ": " : "",
            ctx ? wt_context_errmsg(ctx) : "");
    return 1;
}

int main(void)
{
    /* texture corners -> output points: the far edge narrow and high, so the
     * periodic plane beyond it recedes towards a horizon just above the
     * image's top edge (y = -10.7); pixels there cover thousands of texels */
    static const double src[8] = { 0, 0, TEX, 0, TEX, TEX, 0, TEX };
    static const double dst[8] = { 0.3 * OUT, 0.3 * OUT, 0.7 * OUT, 0.3 * OUT,
                                   1.0 * OUT, 1.0 * OUT, 0.0,       1.0 * OUT };
    const size_t n_out = (size_t)OUT * OUT * CHANNELS;
    float *texels = malloc((size_t)TEX * TEX * CHANNELS * sizeof *texels);
    float *interp = malloc(n_out * sizeof *interp);
    float *direct = malloc(n_out * sizeof *direct);
    wt_context *ctx = NULL;
    wt_texture *tex = NULL;
    wt_mapping map;
    wt_prefilter filter;
    wt_warp_params params;
    double psnr = 0.0;
    int rc = 1;
    wt_status st;

    printf("libwavetex %s (header %s)\n", wt_version_string(), WT_VERSION_STRING);
    if (!texels || !interp || !direct) {
        fprintf(stderr, "warp_plane: out of memory\n");
        goto done;
    }
    make_texture(texels);

    st = wt_context_create(&ctx);
    if (failed(ctx, st, "wt_context_create"))
        goto done;
    /* NULL texture params: the defaults (periodic wrap, every level, Eq. (8)) */
    st = wt_texture_create(ctx, texels, TEX, TEX, CHANNELS, NULL, &tex);
    if (failed(ctx, st, "wt_texture_create"))
        goto done;
    st = wt_mapping_perspective(ctx, src, dst, &map);
    if (failed(ctx, st, "wt_mapping_perspective"))
        goto done;
    wt_prefilter_defaults(&filter, WT_FILTER_GAUSSIAN);

    wt_warp_params_defaults(&params); /* method WT_METHOD_INTERP, tol 1e-3 */
    st = wt_warp(ctx, tex, &map, &filter, OUT, OUT, &params, interp, NULL);
    if (failed(ctx, st, "wt_warp (interp)"))
        goto done;
    params.method = WT_METHOD_DIRECT;
    st = wt_warp(ctx, tex, &map, &filter, OUT, OUT, &params, direct, NULL);
    if (failed(ctx, st, "wt_warp (direct)"))
        goto done;

    st = wt_psnr(direct, interp, n_out, 1.0, &psnr);
    if (failed(ctx, st, "wt_psnr"))
        goto done;
    printf("%dx%d RGB checkerboard (seed %u) on a plane to the horizon, %dx%d output, "
           "gaussian sigma %g\n", TEX, TEX, SEED, OUT, OUT, filter.sigma);
    printf("PSNR interp against direct: %.2f dB (threshold %.0f dB)\n", psnr, MIN_PSNR_DB);
    printf("CRC-32 of the interp image: %08lx\n",
           (unsigned long)crc32_bytes(interp, n_out * sizeof *interp));
    if (psnr > MIN_PSNR_DB) {
        rc = 0;
    } else {
        fprintf(stderr, "warp_plane: PSNR %.2f dB is not above %.0f dB\n", psnr, MIN_PSNR_DB);
    }
done:
    wt_texture_free(tex);
    wt_context_free(ctx);
    free(texels);
    free(interp);
    free(direct);
    return rc;
}
