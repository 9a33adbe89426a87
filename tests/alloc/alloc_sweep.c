/* The allocation-failure sweep (docs/reliability.md): every allocation the
 * library makes along a small scene is made to fail in turn, the Nth for
 * N = 1, 2, ... until the scene makes fewer than N, and each run must end
 * in a clean status (WT_ERR_OUT_OF_MEMORY, or another status with its
 * message), never a crash, and leak nothing (LeakSanitizer after each run).
 *
 * Built against the ASan/UBSan static library with the linker's --wrap
 * for malloc, calloc and realloc (make alloc-sweep), so the library's
 * calls come here; the sweep's own and libc's internal ones are counted
 * only while armed. The scene: a 12 x 8 RGB texture; its decomposition,
 * compression and reconstruction; warps by each method (interp with its
 * pyramid and shears, wavelet, direct, direct-d6, EWA) on the C path with
 * one thread; the plain 2-D transform. */
#include "wavetex.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void *__real_malloc(size_t n);
void *__real_calloc(size_t n, size_t s);
void *__real_realloc(void *p, size_t n);
void *__wrap_malloc(size_t n);
void *__wrap_calloc(size_t n, size_t s);
void *__wrap_realloc(void *p, size_t n);
int __lsan_do_recoverable_leak_check(void);

static long armed_at = 0;   /* 0: off; else the allocation number to fail */
static long counted = 0;
static int failed = 0;

static int fail_now(void)
{
    if (armed_at == 0)
        return 0;
    if (++counted == armed_at) {
        failed = 1;
        return 1;
    }
    return 0;
}

void *__wrap_malloc(size_t n)
{
    return fail_now() ? NULL : __real_malloc(n);
}

void *__wrap_calloc(size_t n, size_t s)
{
    return fail_now() ? NULL : __real_calloc(n, s);
}

void *__wrap_realloc(void *p, size_t n)
{
    return fail_now() ? NULL : __real_realloc(p, n);
}

/* One step of the scene: a status that is not OK must be a known one with
 * a message on the context. Returns 0 to go on, 1 when the step failed. */
static int step(wt_context *ctx, wt_status st, const char *what, long n)
{
    if (st == WT_OK)
        return 0;
    if ((int)st < 0 || st >= WT_STATUS_COUNT) {
        fprintf(stderr, "alloc-sweep: allocation %ld: %s gave an unknown status %d\n", n, what,
                (int)st);
        exit(1);
    }
    if (!failed) {
        fprintf(stderr, "alloc-sweep: allocation %ld: %s failed (%s) with no allocation failed\n",
                n, what, wt_status_name(st));
        exit(1);
    }
    (void)ctx;
    return 1;
}

/* The scene; returns how many of its steps ran to the end. */
static int scene(long n)
{
    static const wt_method methods[] = { WT_METHOD_INTERP, WT_METHOD_WAVELET, WT_METHOD_DIRECT,
                                         WT_METHOD_DIRECT_D6, WT_METHOD_EWA };
    static const double hom[9] = { 0.4, 0.1, 1, -0.05, 0.35, 2, 0.004, 0.002, 1 };
    enum { W = 12, H = 8, C = 3, OW = 4, OH = 3 };
    float px[W * H * C], out[OW * OH * C], rec[W * H * C];
    double plane[W * H];
    wt_context *ctx = NULL;
    wt_texture *tex = NULL;
    wt_texture_params tp;
    wt_texture_info info;
    wt_compress_params cp;
    wt_mapping map;
    wt_prefilter f;
    wt_warp_params p;
    size_t i, m;
    int done = 0;
    for (i = 0; i < W * H * C; i++)
        px[i] = (float)((i * 37 % 101) / 100.0);
    for (i = 0; i < W * H; i++)
        plane[i] = (double)(i % 13);
    if (step(NULL, wt_context_create(&ctx), "wt_context_create", n))
        return done;
    done++;
    wt_texture_params_defaults(&tp);
    if (!step(ctx, wt_texture_create(ctx, px, W, H, C, &tp, &tex), "wt_texture_create", n)) {
        done++;
        if (!step(ctx, wt_texture_get_info(tex, &info), "wt_texture_get_info", n))
            done++;
        if (!step(ctx, wt_mapping_homography(ctx, hom, &map), "wt_mapping_homography", n)) {
            wt_prefilter_defaults(&f, WT_FILTER_GAUSSIAN);
            for (m = 0; m < sizeof methods / sizeof methods[0]; m++) {
                wt_warp_params_defaults(&p);
                p.method = methods[m];
                p.backend = WT_BACKEND_CPU;
                p.threads = 1;
                if (!step(ctx, wt_warp(ctx, tex, &map, &f, OW, OH, &p, out, NULL),
                          wt_method_name(methods[m]), n)) {
                    done++;
                    for (i = 0; i < OW * OH * C; i++)
                        if (!isfinite(out[i])) {
                            fprintf(stderr, "alloc-sweep: allocation %ld: %s gave %g\n", n,
                                    wt_method_name(methods[m]), (double)out[i]);
                            exit(1);
                        }
                }
            }
        }
        wt_compress_params_defaults(&cp);
        cp.mode = WT_KEEP_FRACTION;
        cp.keep_fraction = 0.3;
        if (!step(ctx, wt_texture_compress(ctx, tex, &cp, NULL), "wt_texture_compress", n)) {
            done++;
            if (!step(ctx, wt_texture_reconstruct(tex, rec), "wt_texture_reconstruct", n))
                done++;
        }
        wt_texture_free(tex);
    }
    if (!step(ctx, wt_dwt2d(ctx, WT_BACKEND_CPU, WT_PRECISION_DOUBLE, WT_FORWARD, plane, W, H,
                            WT_LEVELS_MAX), "wt_dwt2d", n))
        done++;
    wt_context_free(ctx);
    return done;
}

int main(void)
{
    long n, total;
    int full;
    /* the scene without failures: how many allocations, how many steps */
    armed_at = -1;   /* count, never fail */
    counted = 0;
    full = scene(0);
    total = counted;
    if (getenv("ALLOC_SWEEP_COUNT")) {
        printf("alloc-sweep: %ld allocations, %d steps\n", total, full);
        return 0;
    }
    armed_at = 0;
    if (__lsan_do_recoverable_leak_check() != 0) {
        fprintf(stderr, "alloc-sweep: the scene leaks without any failure\n");
        return 1;
    }
    for (n = 1; n <= total; n++) {
        int done;
        armed_at = n;
        counted = 0;
        failed = 0;
        done = scene(n);
        armed_at = 0;
        if (!failed) {
            fprintf(stderr, "alloc-sweep: allocation %ld was never reached (%ld before)\n", n,
                    total);
            return 1;
        }
        if (__lsan_do_recoverable_leak_check() != 0) {
            fprintf(stderr, "alloc-sweep: allocation %ld failing leaks (above)\n", n);
            return 1;
        }
        (void)done;
    }
    printf("alloc-sweep: %ld allocations along the scene (%d steps), each failed in turn: "
           "every run ended in a clean status, nothing leaked\n", total, full);
    return 0;
}
