/* D6 lifting, one 2-D level, written once for float and double.
 * Included by lib/transform/dwt.c with REAL (the element type) and SUFFIX (_f or _d)
 * defined. Convention (docs/math.md): natural indexing, so after the four
 * lifting steps the outputs are read one position on (index m + 1); that is
 * PyWavelets' periodized step shifted back by one. */

#define CAT_(a, b) a##b
#define CAT(a, b) CAT_(a, b)
#define FN(name) CAT(name, SUFFIX)

/* One level along a strided sequence x[0], x[step], ... of length n (even,
 * >= 6), in place; tmp holds n elements. */
static void FN(level_1d)(REAL *x, size_t step, size_t n, wt_direction dir, REAL *tmp)
{
    const REAL A = (REAL)WT_D6_A, B = (REAL)WT_D6_B, B1 = (REAL)WT_D6_B1;
    const REAL G = (REAL)WT_D6_G, G1 = (REAL)WT_D6_G1, D = (REAL)WT_D6_D;
    const REAL Z = (REAL)WT_D6_Z, ZI = (REAL)WT_D6_ZINV;
    size_t n2 = n / 2, l;
    REAL *s = tmp, *d = tmp + n2;
    if (dir == WT_FORWARD) {
        for (l = 0; l < n2; l++) {               /* split, step 1 */
            d[l] = x[(2 * l + 1) * step];
            s[l] = x[(2 * l) * step] + A * d[l];
        }
        for (l = 0; l + 1 < n2; l++)             /* step 2 */
            d[l] += B * s[l + 1] + B1 * s[l];
        d[n2 - 1] += B * s[0] + B1 * s[n2 - 1];
        s[0] += G * d[0] + G1 * d[n2 - 1];       /* step 3 */
        for (l = 1; l < n2; l++)
            s[l] += G * d[l] + G1 * d[l - 1];
        for (l = 0; l < n2; l++) {               /* step 4, scale, shift */
            size_t src = (l + 1 == n2) ? 0 : l + 1;
            x[l * step] = Z * s[src];
            x[(n2 + l) * step] = -ZI * (d[src] + D * s[src]);
        }
    } else {
        for (l = 0; l < n2; l++) {               /* unshift, unscale, undo 4 */
            size_t src = (l == 0) ? n2 - 1 : l - 1;
            s[l] = ZI * x[src * step];
            d[l] = -Z * x[(n2 + src) * step] - D * s[l];
        }
        s[0] -= G * d[0] + G1 * d[n2 - 1];       /* undo 3 */
        for (l = 1; l < n2; l++)
            s[l] -= G * d[l] + G1 * d[l - 1];
        for (l = 0; l < n2; l++) {               /* undo 2 and 1, merge */
            REAL dl = d[l] - B * s[l + 1 == n2 ? 0 : l + 1] - B1 * s[l];
            x[(2 * l) * step] = s[l] - A * dl;
            x[(2 * l + 1) * step] = dl;
        }
    }
}

/* Column pass: the same lifting with whole rows as the vector elements, so
 * every step is a contiguous loop over the block's width (cache friendly).
 * tmp holds w * h elements. */
static void FN(columns)(REAL *p, size_t stride, size_t w, size_t h, wt_direction dir, REAL *tmp)
{
    const REAL A = (REAL)WT_D6_A, B = (REAL)WT_D6_B, B1 = (REAL)WT_D6_B1;
    const REAL G = (REAL)WT_D6_G, G1 = (REAL)WT_D6_G1, D = (REAL)WT_D6_D;
    const REAL Z = (REAL)WT_D6_Z, ZI = (REAL)WT_D6_ZINV;
    size_t h2 = h / 2, l, x;
    REAL *S = tmp, *Dv = tmp + h2 * w;
#define ROW_S(i) (S + (i) * w)
#define ROW_D(i) (Dv + (i) * w)
#define NEXT(i) ((i) + 1 == h2 ? 0 : (i) + 1)
#define PREV(i) ((i) == 0 ? h2 - 1 : (i) - 1)
    if (dir == WT_FORWARD) {
        for (l = 0; l < h2; l++) {                       /* split, step 1 */
            const REAL *e = p + (2 * l) * stride, *o = e + stride;
            REAL *sl = ROW_S(l), *dl = ROW_D(l);
            for (x = 0; x < w; x++) {
                dl[x] = o[x];
                sl[x] = e[x] + A * o[x];
            }
        }
        for (l = 0; l < h2; l++) {                       /* step 2 */
            REAL *dl = ROW_D(l);
            const REAL *sl = ROW_S(l), *sn = ROW_S(NEXT(l));
            for (x = 0; x < w; x++)
                dl[x] += B * sn[x] + B1 * sl[x];
        }
        for (l = 0; l < h2; l++) {                       /* step 3 */
            REAL *sl = ROW_S(l);
            const REAL *dl = ROW_D(l), *dp = ROW_D(PREV(l));
            for (x = 0; x < w; x++)
                sl[x] += G * dl[x] + G1 * dp[x];
        }
        for (l = 0; l < h2; l++) {                       /* step 4, scale, shift */
            const REAL *sl = ROW_S(NEXT(l)), *dl = ROW_D(NEXT(l));
            REAL *oa = p + l * stride, *od = p + (h2 + l) * stride;
            for (x = 0; x < w; x++) {
                oa[x] = Z * sl[x];
                od[x] = -ZI * (dl[x] + D * sl[x]);
            }
        }
    } else {
        for (l = 0; l < h2; l++) {                       /* unshift, unscale, undo 4 */
            const REAL *ia = p + PREV(l) * stride, *id = p + (h2 + PREV(l)) * stride;
            REAL *sl = ROW_S(l), *dl = ROW_D(l);
            for (x = 0; x < w; x++) {
                sl[x] = ZI * ia[x];
                dl[x] = -Z * id[x] - D * sl[x];
            }
        }
        for (l = 0; l < h2; l++) {                       /* undo 3 */
            REAL *sl = ROW_S(l);
            const REAL *dl = ROW_D(l), *dp = ROW_D(PREV(l));
            for (x = 0; x < w; x++)
                sl[x] -= G * dl[x] + G1 * dp[x];
        }
        for (l = 0; l < h2; l++) {                       /* undo 2 and 1, merge */
            const REAL *sl = ROW_S(l), *sn = ROW_S(NEXT(l)), *dl = ROW_D(l);
            REAL *oe = p + (2 * l) * stride, *oo = oe + stride;
            for (x = 0; x < w; x++) {
                REAL d0 = dl[x] - B * sn[x] - B1 * sl[x];
                oe[x] = sl[x] - A * d0;
                oo[x] = d0;
            }
        }
    }
#undef ROW_S
#undef ROW_D
#undef NEXT
#undef PREV
}

/* One 2-D level on the top-left w x h block: rows then columns forward,
 * columns then rows inverse. tmp holds w * h elements. */
static void FN(level_2d)(REAL *plane, size_t stride, size_t w, size_t h, wt_direction dir, REAL *tmp)
{
    size_t y;
    if (dir == WT_FORWARD) {
        for (y = 0; y < h; y++)
            FN(level_1d)(plane + y * stride, 1, w, dir, tmp);
        FN(columns)(plane, stride, w, h, dir, tmp);
    } else {
        FN(columns)(plane, stride, w, h, dir, tmp);
        for (y = 0; y < h; y++)
            FN(level_1d)(plane + y * stride, 1, w, dir, tmp);
    }
}

/* `levels` 2-D levels on a width x height plane (levels already checked). */
static wt_status FN(dwt2d_cpu)(REAL *plane, size_t width, size_t height, int levels, wt_direction dir)
{
    REAL *tmp;
    int j;
    if (levels == 0)
        return WT_OK;
    tmp = malloc(width * height * sizeof *tmp);
    if (!tmp)
        return WT_ERR_OUT_OF_MEMORY;
    if (dir == WT_FORWARD) {
        for (j = 0; j < levels; j++)
            FN(level_2d)(plane, width, width >> j, height >> j, dir, tmp);
    } else {
        for (j = levels - 1; j >= 0; j--)
            FN(level_2d)(plane, width, width >> j, height >> j, dir, tmp);
    }
    free(tmp);
    return WT_OK;
}

static wt_status FN(dwt1d_cpu)(REAL *x, size_t n, int levels, wt_direction dir)
{
    REAL *tmp;
    int j;
    if (levels == 0)
        return WT_OK;
    tmp = malloc(n * sizeof *tmp);
    if (!tmp)
        return WT_ERR_OUT_OF_MEMORY;
    if (dir == WT_FORWARD) {
        for (j = 0; j < levels; j++)
            FN(level_1d)(x, 1, n >> j, dir, tmp);
    } else {
        for (j = levels - 1; j >= 0; j--)
            FN(level_1d)(x, 1, n >> j, dir, tmp);
    }
    free(tmp);
    return WT_OK;
}

#undef FN
#undef CAT
#undef CAT_
