/* Status table, version, context basics. */
#include "suites.h"
#include "wavetex.h"

#include <stdint.h>
#include <stdio.h>
#include <string.h>

START_TEST(status_strings_cover_the_table)
{
    int s, t;
    ck_assert_int_eq(WT_OK, 0);
    for (s = 0; s < WT_STATUS_COUNT; s++) {
        const char *msg = wt_status_string((wt_status)s);
        ck_assert_ptr_nonnull(msg);
        ck_assert_int_gt((int)strlen(msg), 0);
        ck_assert_str_ne(msg, "unknown status");
        for (t = 0; t < s; t++)
            ck_assert_str_ne(wt_status_name((wt_status)s), wt_status_name((wt_status)t));
    }
    ck_assert_str_eq(wt_status_string(WT_STATUS_COUNT), "unknown status");
    ck_assert_str_eq(wt_status_string((wt_status)-1), "unknown status");
    ck_assert_str_eq(wt_status_name(WT_ERR_SIZE), "ERR_SIZE");
}
END_TEST

START_TEST(version_matches_macros)
{
    char expect[32];
    snprintf(expect, sizeof expect, "%d.%d.%d", WT_VERSION_MAJOR, WT_VERSION_MINOR,
             WT_VERSION_PATCH);
    ck_assert_str_eq(wt_version_string(), expect);
    ck_assert_str_eq(wt_version_string(), WT_VERSION_STRING);
    ck_assert_int_eq(wt_version_number(), WT_VERSION_NUMBER);
}
END_TEST

START_TEST(context_lifecycle)
{
    wt_context *ctx = NULL;
    ck_assert_int_eq(wt_context_create(NULL), WT_ERR_NULL);
    ck_assert_int_eq(wt_context_create(&ctx), WT_OK);
    ck_assert_ptr_nonnull(ctx);
    ck_assert_str_eq(wt_context_errmsg(ctx), "");
    ck_assert_str_eq(wt_context_errmsg(NULL), "");
    wt_context_free(ctx);
    wt_context_free(NULL);
    wt_texture_free(NULL);
}
END_TEST

/* The growth rule (docs/abi.md, "Growing a struct"): a public struct keeps
 * its size when a member takes reserved space. These are the sizes on
 * LP64 (x86-64, aarch64); a change here is an ABI break unless the soname
 * is raised with it. */
START_TEST(public_structs_keep_their_sizes)
{
    if (sizeof(void *) != 8 || sizeof(long) != 8)
        return;   /* the sizes below are LP64's */
    ck_assert_uint_eq(sizeof(wt_device_info), 552);
    ck_assert_uint_eq(sizeof(wt_texture_params), 64);
    ck_assert_uint_eq(sizeof(wt_texture_info), 128);
    ck_assert_uint_eq(sizeof(wt_compress_params), 64);
    ck_assert_uint_eq(sizeof(wt_compress_report), 1088);
    ck_assert_uint_eq(sizeof(wt_prefilter), 64);
    ck_assert_uint_eq(sizeof(wt_warp_params), 256);
    ck_assert_uint_eq(sizeof(wt_warp_stats), 320);
}
END_TEST

static void assert_zero(const uint64_t *slots, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++)
        ck_assert_uint_eq(slots[i], 0);
}

/* The reserved space an old caller passes holds the defaults a newer
 * library writes there, and zero today: every initialiser clears it. */
START_TEST(defaults_clear_the_reserved_space)
{
    wt_warp_params wp;
    wt_texture_params tp;
    wt_compress_params cp;
    wt_prefilter f;
    memset(&wp, 0xab, sizeof wp);
    memset(&tp, 0xab, sizeof tp);
    memset(&cp, 0xab, sizeof cp);
    memset(&f, 0xab, sizeof f);
    wt_warp_params_defaults(&wp);
    wt_texture_params_defaults(&tp);
    wt_compress_params_defaults(&cp);
    wt_prefilter_defaults(&f, WT_FILTER_GAUSSIAN);
    assert_zero(wp.reserved, sizeof wp.reserved / sizeof wp.reserved[0]);
    assert_zero(tp.reserved, sizeof tp.reserved / sizeof tp.reserved[0]);
    assert_zero(cp.reserved, sizeof cp.reserved / sizeof cp.reserved[0]);
    assert_zero(f.reserved, sizeof f.reserved / sizeof f.reserved[0]);
}
END_TEST

/* Every public function of wavetex.h given NULL for each pointer argument
 * in turn, the others valid: a status (WT_ERR_NULL where the pointer is
 * required), never a crash. The functions that return no status give what
 * the header says for NULL. A valid call of each comes first, so a NULL
 * refusal is the pointer's and not some other argument's. */
static int user_forward(void *u, double a, double b, double *x, double *y)
{
    (void)u;
    *x = a;
    *y = b;
    return 1;
}

static int user_jacobian(void *u, double a, double b, double *det)
{
    (void)u;
    (void)a;
    (void)b;
    *det = 1;
    return 1;
}

START_TEST(null_pointers_give_a_status)
{
    static const double ident[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
    static const double square[8] = { 0, 0, 8, 0, 8, 8, 0, 8 };
    float pixels[8 * 8], out[4 * 4];
    double plane[8 * 8], psnr;
    wt_context *ctx = NULL;
    wt_texture *tex = NULL;
    wt_mapping map;
    wt_prefilter filter;
    wt_compress_params cp;
    wt_compress_report report;
    wt_texture_info info;
    wt_device_info dev;
    size_t i, pw = 0, ph = 0;
    int count = -1;

    for (i = 0; i < 8 * 8; i++) {
        pixels[i] = (float)(i % 7) / 7.0f;
        plane[i] = pixels[i];
    }
    ck_assert_int_eq(wt_context_create(&ctx), WT_OK);
    ck_assert_int_eq(wt_texture_create(ctx, pixels, 8, 8, 1, NULL, &tex), WT_OK);
    ck_assert_int_eq(wt_mapping_homography(ctx, ident, &map), WT_OK);
    wt_prefilter_defaults(&filter, WT_FILTER_GAUSSIAN);
    wt_compress_params_defaults(&cp);

    /* Context and device. */
    ck_assert_int_eq(wt_context_opencl(NULL), WT_ERR_NULL);
    ck_assert_int_eq(wt_context_device(NULL, &dev), WT_ERR_NULL);
    ck_assert_int_eq(wt_context_device(ctx, NULL), WT_ERR_NULL);
    ck_assert_int_eq(wt_context_set_work_group(NULL, 0, 0), WT_ERR_NULL);
    ck_assert_int_eq(wt_opencl_devices(NULL, 1, &count), WT_ERR_NULL);
    ck_assert_int_eq(wt_opencl_devices(&dev, 1, NULL), WT_ERR_NULL);

    /* Transforms. */
    ck_assert_int_eq(wt_dwt1d(WT_PRECISION_DOUBLE, WT_FORWARD, NULL, 12, 1), WT_ERR_NULL);
    ck_assert_int_eq(wt_dwt2d(NULL, WT_BACKEND_CPU, WT_PRECISION_DOUBLE, WT_FORWARD, plane, 8,
                              8, WT_LEVELS_MAX), WT_OK);   /* ctx may be NULL on the CPU */
    ck_assert_int_eq(wt_dwt2d(ctx, WT_BACKEND_CPU, WT_PRECISION_DOUBLE, WT_FORWARD, NULL, 8,
                              8, WT_LEVELS_MAX), WT_ERR_NULL);
    ck_assert_int_eq(wt_dwt2d(NULL, WT_BACKEND_OPENCL, WT_PRECISION_DOUBLE, WT_FORWARD, plane,
                              8, 8, WT_LEVELS_MAX), WT_ERR_NULL);
    ck_assert_int_eq(wt_projection(WT_FORWARD, NULL, 8, 8), WT_ERR_NULL);
    ck_assert_int_eq(wt_projection_1d(WT_FORWARD, NULL, 8), WT_ERR_NULL);

    /* CRS: a NULL matrix is empty. */
    ck_assert_int_eq(wt_crs_row_lower_bound(NULL, 0, 0), 0);
    ck_assert_uint_eq(wt_crs_bytes(NULL), 0);

    /* Texture. */
    wt_texture_params_defaults(NULL);
    wt_compress_params_defaults(NULL);
    {
        wt_texture *t2 = NULL;
        ck_assert_int_eq(wt_texture_create(NULL, pixels, 8, 8, 1, NULL, &t2), WT_OK);
        wt_texture_free(t2);   /* ctx and params may be NULL */
        ck_assert_int_eq(wt_texture_create(ctx, NULL, 8, 8, 1, NULL, &t2), WT_ERR_NULL);
        ck_assert_int_eq(wt_texture_create(ctx, pixels, 8, 8, 1, NULL, NULL), WT_ERR_NULL);
    }
    {
        size_t pw2 = 0, ph2 = 0;
        const int levels = wt_texture_levels_max(64, 32, WT_WRAP_MIRROR, &pw2, &ph2);
        ck_assert_int_gt(levels, 0);
        ck_assert_int_eq(wt_texture_levels_max(64, 32, WT_WRAP_MIRROR, NULL, NULL), levels);
        ck_assert_int_eq(wt_texture_levels_max(64, 32, WT_WRAP_MIRROR, &pw, NULL), levels);
        ck_assert_int_eq(wt_texture_levels_max(64, 32, WT_WRAP_MIRROR, NULL, &ph), levels);
        ck_assert_uint_eq(pw, pw2);
        ck_assert_uint_eq(ph, ph2);
    }
    ck_assert_int_eq(wt_texture_get_info(tex, &info), WT_OK);
    ck_assert_int_eq(wt_texture_get_info(NULL, &info), WT_ERR_NULL);
    ck_assert_int_eq(wt_texture_get_info(tex, NULL), WT_ERR_NULL);
    ck_assert_ptr_null(wt_texture_band(NULL, 0, WT_SUBBAND_S));
    ck_assert_int_eq(wt_texture_compress(ctx, tex, &cp, &report), WT_OK);
    ck_assert_int_eq(wt_texture_compress(NULL, tex, &cp, NULL), WT_OK);   /* both optional */
    ck_assert_int_eq(wt_texture_compress(ctx, NULL, &cp, &report), WT_ERR_NULL);
    ck_assert_int_eq(wt_texture_compress(ctx, tex, NULL, &report), WT_ERR_NULL);
    ck_assert_int_eq(wt_texture_reconstruct(NULL, pixels), WT_ERR_NULL);
    ck_assert_int_eq(wt_texture_reconstruct(tex, NULL), WT_ERR_NULL);
    ck_assert_int_eq(wt_psnr(NULL, pixels, 4, 1, &psnr), WT_ERR_NULL);
    ck_assert_int_eq(wt_psnr(pixels, NULL, 4, 1, &psnr), WT_ERR_NULL);
    ck_assert_int_eq(wt_psnr(pixels, pixels, 4, 1, NULL), WT_ERR_NULL);

    /* Mappings. */
    ck_assert_int_eq(wt_mapping_homography(NULL, ident, &map), WT_OK);   /* ctx optional */
    ck_assert_int_eq(wt_mapping_homography(ctx, NULL, &map), WT_ERR_NULL);
    ck_assert_int_eq(wt_mapping_homography(ctx, ident, NULL), WT_ERR_NULL);
    ck_assert_int_eq(wt_mapping_perspective(ctx, square, square, &map), WT_OK);
    ck_assert_int_eq(wt_mapping_perspective(ctx, NULL, square, &map), WT_ERR_NULL);
    ck_assert_int_eq(wt_mapping_perspective(ctx, square, NULL, &map), WT_ERR_NULL);
    ck_assert_int_eq(wt_mapping_perspective(ctx, square, square, NULL), WT_ERR_NULL);
    ck_assert_int_eq(wt_mapping_callbacks(ctx, user_forward, user_jacobian, user_forward, NULL,
                                          &map), WT_OK);   /* user may be NULL */
    ck_assert_int_eq(wt_mapping_callbacks(ctx, NULL, user_jacobian, user_forward, NULL, &map),
                     WT_ERR_NULL);
    ck_assert_int_eq(wt_mapping_callbacks(ctx, user_forward, NULL, user_forward, NULL, &map),
                     WT_ERR_NULL);
    ck_assert_int_eq(wt_mapping_callbacks(ctx, user_forward, user_jacobian, NULL, NULL, &map),
                     WT_ERR_NULL);
    ck_assert_int_eq(wt_mapping_callbacks(ctx, user_forward, user_jacobian, user_forward, NULL,
                                          NULL), WT_ERR_NULL);
    ck_assert_int_eq(wt_mapping_homography(ctx, ident, &map), WT_OK);

    /* Prefilters and parameters. */
    wt_prefilter_defaults(NULL, WT_FILTER_BOX);
    ck_assert_int_eq(wt_prefilter_by_name(NULL, &filter), WT_ERR_NULL);
    ck_assert_int_eq(wt_prefilter_by_name("box", NULL), WT_ERR_NULL);
    ck_assert(wt_prefilter_eval(NULL, 0, 0) == 0.0);
    wt_warp_params_defaults(NULL);
    wt_warp_params_set_tol(NULL, 1e-3);

    /* The warp: params and stats are optional, the rest required. */
    ck_assert_int_eq(wt_warp(NULL, tex, &map, &filter, 4, 4, NULL, out, NULL), WT_OK);
    ck_assert_int_eq(wt_warp(ctx, NULL, &map, &filter, 4, 4, NULL, out, NULL), WT_ERR_NULL);
    ck_assert_int_eq(wt_warp(ctx, tex, NULL, &filter, 4, 4, NULL, out, NULL), WT_ERR_NULL);
    ck_assert_int_eq(wt_warp(ctx, tex, &map, NULL, 4, 4, NULL, out, NULL), WT_ERR_NULL);
    ck_assert_int_eq(wt_warp(ctx, tex, &map, &filter, 4, 4, NULL, NULL, NULL), WT_ERR_NULL);

    wt_texture_free(tex);
    wt_context_free(ctx);
}
END_TEST

/* The period of a side near SIZE_MAX does not fit in a size_t: -1, not a
 * wrapped period (2 * SIZE_MAX is SIZE_MAX - 1 modulo 2^64). */
START_TEST(levels_max_refuses_a_period_beyond_size_t)
{
    size_t pw = 7, ph = 7;
    ck_assert_int_eq(wt_texture_levels_max(SIZE_MAX, SIZE_MAX, WT_WRAP_MIRROR, &pw, &ph), -1);
    ck_assert_int_eq(wt_texture_levels_max(SIZE_MAX / 2 + 1, 8, WT_WRAP_MIRROR, &pw, &ph), -1);
    ck_assert_int_eq(wt_texture_levels_max(8, SIZE_MAX - 3, WT_WRAP_CLAMP, &pw, &ph), -1);
    ck_assert_uint_eq(pw, 7);   /* untouched on refusal */
    ck_assert_uint_eq(ph, 7);
    /* The largest mirror side whose period fits still has one. */
    ck_assert_int_ge(wt_texture_levels_max(SIZE_MAX / 2, 8, WT_WRAP_MIRROR, &pw, &ph), 0);
    ck_assert_uint_eq(pw, SIZE_MAX / 2 * 2);
    ck_assert_int_ge(wt_texture_levels_max(SIZE_MAX, SIZE_MAX, WT_WRAP_PERIODIC, &pw, &ph), 0);
    ck_assert_uint_eq(pw, SIZE_MAX);
}
END_TEST

Suite *suite_status(void)
{
    Suite *s = suite_create("status");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, status_strings_cover_the_table);
    tcase_add_test(tc, version_matches_macros);
    tcase_add_test(tc, context_lifecycle);
    tcase_add_test(tc, public_structs_keep_their_sizes);
    tcase_add_test(tc, defaults_clear_the_reserved_space);
    tcase_add_test(tc, null_pointers_give_a_status);
    tcase_add_test(tc, levels_max_refuses_a_period_beyond_size_t);
    suite_add_tcase(s, tc);
    return s;
}
