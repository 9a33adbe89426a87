/* Screen-space prefilters h (in output pixels), unnormalised: the warp
 * divides by the filter's integral, so only the shape matters. */
#include "scene/scene.h"

#include <math.h>
#include <string.h>

#define WT_PI_ 3.14159265358979323846

static const char *const filter_names[] = { "gaussian", "box",     "tent", "raised-cosine",
                                            "mitchell", "lanczos3", "disc", "user" };

void wt_prefilter_defaults(wt_prefilter *filter, wt_filter_kind kind)
{
    if (!filter)
        return;
    memset(filter, 0, sizeof *filter);
    filter->kind = kind;
    filter->sigma = 0.5;
    switch (kind) {
    case WT_FILTER_GAUSSIAN: filter->radius = 2.0; break;   /* 4 sigma: exp(-8) = 3e-4 */
    case WT_FILTER_BOX: filter->radius = 0.5; break;        /* the pixel square */
    case WT_FILTER_TENT: filter->radius = 1.0; break;
    case WT_FILTER_RAISED_COSINE: filter->radius = 1.0; break;
    case WT_FILTER_MITCHELL: filter->radius = 2.0; break;   /* its natural support */
    case WT_FILTER_LANCZOS3: filter->radius = 3.0; break;   /* ditto */
    case WT_FILTER_DISC: filter->radius = 0.5; break;
    case WT_FILTER_USER:
    default: filter->radius = 1.0; break;
    }
}

wt_status wt_prefilter_by_name(const char *name, wt_prefilter *filter)
{
    int k;
    if (!name || !filter)
        return WT_ERR_NULL;
    /* "user" needs a function, so it has no name to choose it by. */
    for (k = 0; k < WT_FILTER_USER; k++)
        if (strcmp(name, filter_names[k]) == 0) {
            wt_prefilter_defaults(filter, (wt_filter_kind)k);
            return WT_OK;
        }
    return WT_ERR_INVALID_ARGUMENT;
}

const char *wt_prefilter_name(wt_filter_kind kind)
{
    if ((int)kind < 0 || kind > WT_FILTER_USER)
        return "unknown";
    return filter_names[kind];
}

static double sinc(double x)
{
    double px;
    if (fabs(x) < 1e-8)
        return 1.0;   /* 1 - (pi x)^2 / 6 differs from 1 by < 2e-16 here */
    px = WT_PI_ * x;
    return sin(px) / px;
}

/* Mitchell-Netravali with B = C = 1/3, t in [0, 2). */
static double mitchell(double t)
{
    const double B = 1.0 / 3.0, C = 1.0 / 3.0;
    if (t < 1)
        return ((12 - 9 * B - 6 * C) * t * t * t + (-18 + 12 * B + 6 * C) * t * t + (6 - 2 * B)) /
               6;
    if (t < 2)
        return ((-B - 6 * C) * t * t * t + (6 * B + 30 * C) * t * t + (-12 * B - 48 * C) * t +
                (8 * B + 24 * C)) /
               6;
    return 0;
}

double wt_prefilter_eval(const wt_prefilter *f, double dx, double dy)
{
    double R, r2 = dx * dx + dy * dy, r;
    double ax = fabs(dx), ay = fabs(dy);
    if (!f)
        return 0.0;   /* no filter, no weight (wavetex.h) */
    R = f->radius;
    switch (f->kind) {
    case WT_FILTER_GAUSSIAN:
        return r2 < R * R ? exp(-r2 / (2 * f->sigma * f->sigma)) : 0.0;
    case WT_FILTER_BOX:
        return ax < R && ay < R ? 1.0 : 0.0;
    case WT_FILTER_TENT:
        return ax < R && ay < R ? (1 - ax / R) * (1 - ay / R) : 0.0;
    case WT_FILTER_DISC:
        return r2 < R * R ? 1.0 : 0.0;
    default:
        break;
    }
    if (!(r2 < R * R))
        return 0.0;
    r = sqrt(r2);
    switch (f->kind) {
    case WT_FILTER_RAISED_COSINE:
        return 0.5 * (1 + cos(WT_PI_ * r / R));
    case WT_FILTER_MITCHELL:
        return mitchell(2 * r / R);
    case WT_FILTER_LANCZOS3: {
        double rp = 3 * r / R;
        return sinc(rp) * sinc(rp / 3);
    }
    case WT_FILTER_USER:
        return f->eval ? f->eval(f->user, r) : 0.0;
    default:
        return 0.0;
    }
}

double wt_prefilter_half_side(const wt_prefilter *f)
{
    /* Every kind vanishes outside the disc or square of the radius. */
    return f->radius;
}
