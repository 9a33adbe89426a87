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

Suite *suite_status(void)
{
    Suite *s = suite_create("status");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, status_strings_cover_the_table);
    tcase_add_test(tc, version_matches_macros);
    tcase_add_test(tc, context_lifecycle);
    suite_add_tcase(s, tc);
    return s;
}
