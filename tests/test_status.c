/* Status table, version, context basics. */
#include "suites.h"
#include "wavetex.h"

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

Suite *suite_status(void)
{
    Suite *s = suite_create("status");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, status_strings_cover_the_table);
    tcase_add_test(tc, version_matches_macros);
    tcase_add_test(tc, context_lifecycle);
    tcase_add_test(tc, public_structs_keep_their_sizes);
    tcase_add_test(tc, defaults_clear_the_reserved_space);
    suite_add_tcase(s, tc);
    return s;
}
