/* The table of methods: wt_method's value -> its implementation. A new
 * method is a file defining its wt_method_ops and a row here (plus its
 * enumerator in include/wavetex.h and its name in the CLI's --method). */
#include "methods/method.h"

#include <stddef.h>

static const wt_method_ops *const method_table[] = {
    [WT_METHOD_WAVELET] = &wt_method_wavelet,
    [WT_METHOD_DIRECT] = &wt_method_direct,
    [WT_METHOD_DIRECT_D6] = &wt_method_direct_d6,
    [WT_METHOD_INTERP] = &wt_method_interp,
    [WT_METHOD_BILINEAR] = &wt_method_bilinear,
    [WT_METHOD_TRILINEAR] = &wt_method_trilinear,
    [WT_METHOD_EWA] = &wt_method_ewa,
};

const wt_method_ops *wt_method_ops_of(wt_method method)
{
    const size_t n = sizeof method_table / sizeof method_table[0];
    if ((int)method < 0 || (size_t)method >= n)
        return NULL;
    return method_table[method];
}

const char *wt_method_name(wt_method method)
{
    const wt_method_ops *ops = wt_method_ops_of(method);
    return ops ? ops->name : "unknown";
}
