/* One output pixel: the method's near part (wt_method_ops.pixel) combined
 * with the far part and the sky into the output formula's numerator and
 * denominator, and the pixel's value from them (docs/resampling.md). */
#include "scene/texel.h"
#include "warp/warp.h"

#include <float.h>
#include <math.h>
#include <string.h>

/* When nothing carries weight: the texel containing tau^-1(x0), or the
 * background when x0 has no visible preimage. */
static void fallback_value(const wt_scene *sc, double x0, double y0, double val[4])
{
    double u, v;
    int c;
    if (wt_map_inverse(&sc->map, x0, y0, &u, &v)) {
        wt_texel_fetch(sc, wt_floor64(u), wt_floor64(v), val);
        return;
    }
    for (c = 0; c < sc->tex.channels; c++)
        val[c] = sc->params.background[c];
}

wt_status wt_warp_pixel(const wt_scene *sc, void *work, int merge_here, size_t x, size_t y,
                        wt_pixel_part *part, wt_pixel_stats *ps, wt_footprint *fp)
{
    double sum[4] = { 0, 0, 0, 0 }, wn = 0;
    wt_pixel_at at;
    wt_status st;
    int c;
    at.x = x;
    at.y = y;
    at.x0 = (double)x + 0.5;
    at.y0 = (double)y + 0.5;
    memset(ps, 0, sizeof *ps);
    st = sc->method->pixel(sc, work, merge_here, &at, fp, sum, &wn, ps);
    if (st != WT_OK)
        return st;
    part->den = wn + fp->far_weight + fp->sky_weight;
    for (c = 0; c < 4; c++)
        part->num[c] = sum[c] + fp->far_sum[c] + sc->params.background[c] * fp->sky_weight;
    /* Error estimate: what the tolerance dropped, in weight, times the
     * largest texture deviation it could meet, over the pixel's weight. */
    ps->error = part->den != 0 ? sc->half_range * ps->error / fabs(part->den) : 0;
    return WT_OK;
}

void wt_warp_pixel_value(const wt_scene *sc, size_t x, size_t y, const wt_pixel_part *part,
                         float *o)
{
    double val[4] = { 0, 0, 0, 0 };
    int c;
    if (part->den != 0 && isfinite(part->den)) {
        for (c = 0; c < sc->tex.channels; c++)
            val[c] = part->num[c] / part->den;
    } else {
        fallback_value(sc, (double)x + 0.5, (double)y + 0.5, val);
    }
    /* The stated rule for finite input: a value beyond float's range (a
     * filter's negative lobes on values near FLT_MAX) saturates to
     * +-FLT_MAX, on every method and backend (docs/reliability.md). */
    for (c = 0; c < sc->tex.channels; c++)
        o[c] = val[c] > FLT_MAX ? FLT_MAX : val[c] < -FLT_MAX ? -FLT_MAX : (float)val[c];
}
