/* CRS matrices: the paper's 5 x 5 example, channels, row search. */
#include "texture/crs.h"
#include "suites.h"
#include "test_util.h"

#include <stdlib.h>

START_TEST(paper_example)
{
    static const float dense[25] = { 1, 2, 0, 0, 3,
                                     4, 5, 6, 0, 0,
                                     0, 7, 8, 0, 9,
                                     0, 0, 0, 10, 0,
                                     11, 0, 0, 0, 12 };
    static const int32_t row_ptr[5] = { 0, 3, 6, 9, 10 };
    static const int32_t col_ind[12] = { 0, 1, 4, 0, 1, 2, 1, 2, 4, 3, 0, 4 };
    wt_crs m;
    int i;
    ck_assert_int_eq(wt_crs_build(&m, dense, 25, 1, 5, 0, 0, 5, 5, NULL), WT_OK);
    ck_assert_int_eq(m.start_row, 0);
    ck_assert_int_eq(m.end_row, 4);
    ck_assert_int_eq(m.nnz, 12);
    for (i = 0; i < 5; i++)
        ck_assert_int_eq(m.row_ptr[i], row_ptr[i]);
    ck_assert_int_eq(m.row_ptr[5], 12);   /* end marker read by Fig. 1 as rowPtr[row + 1] */
    for (i = 0; i < 12; i++) {
        ck_assert_int_eq(m.col_ind[i], col_ind[i]);
        ck_assert_float_eq(m.vals[i], (float)(i + 1));
    }
    wt_crs_free(&m);
}
END_TEST

START_TEST(window_channels_and_empty_rows)
{
    /* 2 channels, 4 x 6 plane; window rows 1..3, cols 2..5 */
    enum { W = 6, H = 4, P = W * H };
    float planes[2 * P] = { 0 };
    wt_crs m;
    planes[2 * W + 3] = 1.0f;        /* ch0 at (x3, y2) -> window (r1, c1) */
    planes[P + 2 * W + 3] = -2.0f;   /* ch1 same position */
    planes[P + 3 * W + 5] = 4.0f;    /* ch1 only at (x5, y3) -> (r2, c3) */
    ck_assert_int_eq(wt_crs_build(&m, planes, P, 2, W, 2, 1, 3, 4, NULL), WT_OK);
    ck_assert_int_eq(m.start_row, 1);
    ck_assert_int_eq(m.end_row, 2);
    ck_assert_int_eq(m.nnz, 2);
    ck_assert_int_eq(m.row_ptr[0], 0);
    ck_assert_int_eq(m.row_ptr[1], 1);
    ck_assert_int_eq(m.row_ptr[2], 2);
    ck_assert_int_eq(m.col_ind[0], 1);
    ck_assert_int_eq(m.col_ind[1], 3);
    ck_assert_float_eq(m.vals[0], 1.0f);
    ck_assert_float_eq(m.vals[1], -2.0f);
    ck_assert_float_eq(m.vals[2], 0.0f);
    ck_assert_float_eq(m.vals[3], 4.0f);
    ck_assert_uint_eq(wt_crs_bytes(&m), sizeof m + 3 * 4 + 2 * 4 + 4 * 4);
    wt_crs_free(&m);

    ck_assert_int_eq(wt_crs_build(&m, planes, P, 2, W, 0, 0, 1, 6, NULL), WT_OK);
    ck_assert_int_eq(m.nnz, 0);
    ck_assert_int_eq(m.end_row, m.start_row - 1);
    ck_assert_int_eq(wt_crs_row_lower_bound(&m, 0, 0), 0);
    wt_crs_free(&m);
}
END_TEST

START_TEST(row_lower_bound_matches_scan)
{
    enum { W = 301, H = 7, P = W * H };
    float *d = calloc(P, sizeof *d);
    uint64_t seed = 99;
    wt_crs m;
    int32_t r, c;
    int i;
    for (i = 0; i < P; i++)
        if (tu_rand(&seed) < 0.2) d[i] = 1.0f + (float)i;
    for (i = 0; i < W; i++) d[3 * W + i] = 0.0f;   /* an empty middle row */
    ck_assert_int_eq(wt_crs_build(&m, d, P, 1, W, 0, 0, H, W, NULL), WT_OK);
    for (r = -1; r <= H; r++)
        for (c = -2; c <= W + 1; c++) {
            int32_t got = wt_crs_row_lower_bound(&m, r, c), expect;
            if (r < m.start_row) {
                expect = 0;
            } else if (r > m.end_row) {
                expect = m.nnz;
            } else {
                int32_t e = m.row_ptr[r - m.start_row], end = m.row_ptr[r - m.start_row + 1];
                while (e < end && m.col_ind[e] < c) e++;
                expect = e;
            }
            ck_assert_msg(got == expect, "row %d col %d: %d vs %d", r, c, got, expect);
        }
    wt_crs_free(&m);
    free(d);
}
END_TEST

START_TEST(keep_mask_selects_entries)
{
    float d[6] = { 1, 2, 3, 4, 5, 6 };
    unsigned char keep[6] = { 0, 1, 0, 0, 0, 1 };
    wt_crs m;
    ck_assert_int_eq(wt_crs_build(&m, d, 6, 1, 3, 0, 0, 2, 3, keep), WT_OK);
    ck_assert_int_eq(m.nnz, 2);
    ck_assert_float_eq(m.vals[0], 2.0f);
    ck_assert_float_eq(m.vals[1], 6.0f);
    ck_assert_int_eq(m.start_row, 0);
    ck_assert_int_eq(m.end_row, 1);
    wt_crs_free(&m);
}
END_TEST

Suite *suite_crs(void)
{
    Suite *s = suite_create("crs");
    TCase *tc = tcase_create("crs");
    tcase_add_test(tc, paper_example);
    tcase_add_test(tc, window_channels_and_empty_rows);
    tcase_add_test(tc, row_lower_bound_matches_scan);
    tcase_add_test(tc, keep_mask_selects_entries);
    suite_add_tcase(s, tc);
    return s;
}
