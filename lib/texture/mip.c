/* The box-filtered MIP pyramid of the baseline methods (lib/texture/mip.h). */
#include "texture/mip.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void wt_mip_free(wt_mip *mip)
{
    int l;
    if (!mip)
        return;
    for (l = 0; l < mip->levels; l++)
        free(mip->texels[l]);
    free(mip);
}

wt_status wt_mip_create(const float *pixels, size_t width, size_t height, int channels,
                        wt_mip **out)
{
    wt_mip *m;
    int l;
    *out = NULL;
    if (!pixels || width == 0 || height == 0 || channels < 1 || channels > 4)
        return WT_ERR_INVALID_ARGUMENT;
    m = calloc(1, sizeof *m);
    if (!m)
        return WT_ERR_OUT_OF_MEMORY;
    m->channels = channels;
    for (l = 0; l < WT_MIP_MAX_LEVELS; l++) {
        const size_t w = l == 0 ? width : (m->width[l - 1] + 1) / 2;
        const size_t h = l == 0 ? height : (m->height[l - 1] + 1) / 2;
        float *t;
        size_t x, y;
        int c;
        if (w > SIZE_MAX / h / (size_t)channels / sizeof *t ||
            !(t = malloc(w * h * (size_t)channels * sizeof *t))) {
            wt_mip_free(m);
            return WT_ERR_OUT_OF_MEMORY;
        }
        m->texels[l] = t;
        m->width[l] = w;
        m->height[l] = h;
        m->levels = l + 1;
        if (l == 0) {
            memcpy(t, pixels, w * h * (size_t)channels * sizeof *t);
        } else {
            /* The mean of the block's texels that exist (an odd size's last
             * row and column have one or two). */
            const size_t pw = m->width[l - 1], ph = m->height[l - 1];
            const float *p = m->texels[l - 1];
            for (y = 0; y < h; y++)
                for (x = 0; x < w; x++) {
                    const size_t x1 = 2 * x + 1 < pw ? 2 * x + 1 : 2 * x;
                    const size_t y1 = 2 * y + 1 < ph ? 2 * y + 1 : 2 * y;
                    const double n = (double)((x1 - 2 * x + 1) * (y1 - 2 * y + 1));
                    for (c = 0; c < channels; c++) {
                        double s = 0;
                        size_t i, j;
                        for (j = 2 * y; j <= y1; j++)
                            for (i = 2 * x; i <= x1; i++)
                                s += p[(j * pw + i) * (size_t)channels + (size_t)c];
                        t[(y * w + x) * (size_t)channels + (size_t)c] = (float)(s / n);
                    }
                }
        }
        if (w == 1 && h == 1)
            break;
    }
    *out = m;
    return WT_OK;
}

static int64_t mod64(int64_t a, int64_t n)
{
    const int64_t r = a % n;
    return r < 0 ? r + n : r;
}

/* Index i on an axis of n texels under the wrap; -1: outside (border). */
static int64_t wrap_index(wt_wrap wrap, int64_t i, int64_t n)
{
    switch (wrap) {
    case WT_WRAP_MIRROR:
        i = mod64(i, 2 * n);
        return i >= n ? 2 * n - 1 - i : i;
    case WT_WRAP_CLAMP:
        return i < 0 ? 0 : i >= n ? n - 1 : i;
    case WT_WRAP_BORDER:
        return i < 0 || i >= n ? -1 : i;
    case WT_WRAP_PERIODIC:
    default:
        return mod64(i, n);
    }
}

void wt_mip_texel(const wt_mip *mip, wt_wrap wrap, const float border[4], int level, int64_t ix,
                  int64_t iy, double out[4])
{
    const int64_t w = (int64_t)mip->width[level], h = (int64_t)mip->height[level];
    const int64_t x = wrap_index(wrap, ix, w), y = wrap_index(wrap, iy, h);
    int c;
    if (x < 0 || y < 0) {
        for (c = 0; c < mip->channels; c++)
            out[c] = border[c];
        return;
    }
    {
        const float *p = mip->texels[level] + ((size_t)y * (size_t)w + (size_t)x) *
                                                  (size_t)mip->channels;
        for (c = 0; c < mip->channels; c++)
            out[c] = p[c];
    }
}

void wt_mip_bilinear(const wt_mip *mip, wt_wrap wrap, const float border[4], int level,
                     double u, double v, double out[4])
{
    /* In the level's texel units, centres at integers. */
    const double lim = 4e18;   /* beyond, int64_t would overflow (and no texel is meant) */
    const double sx = (double)mip->width[level] / (double)mip->width[0];
    const double sy = (double)mip->height[level] / (double)mip->height[0];
    const double x = fmax(-lim, fmin(lim, u * sx - 0.5)), y = fmax(-lim, fmin(lim, v * sy - 0.5));
    const double fx = floor(x), fy = floor(y), ax = x - fx, ay = y - fy;
    const int64_t ix = (int64_t)fx, iy = (int64_t)fy;
    double t00[4], t10[4], t01[4], t11[4];
    int c;
    wt_mip_texel(mip, wrap, border, level, ix, iy, t00);
    wt_mip_texel(mip, wrap, border, level, ix + 1, iy, t10);
    wt_mip_texel(mip, wrap, border, level, ix, iy + 1, t01);
    wt_mip_texel(mip, wrap, border, level, ix + 1, iy + 1, t11);
    for (c = 0; c < mip->channels; c++)
        out[c] = (1 - ay) * ((1 - ax) * t00[c] + ax * t10[c]) +
                 ay * ((1 - ax) * t01[c] + ax * t11[c]);
}
