/* Lookup of the kernel sources embedded at build time (scripts/embed-kernels.sh). */
#include "opencl/kernel_sources.h"

#include <string.h>

const wt_kernel_source *wt_kernel_find(const char *name)
{
    size_t i;
    if (!name)
        return NULL;
    for (i = 0; i < wt_kernel_source_count; i++)
        if (strcmp(wt_kernel_sources[i].name, name) == 0)
            return &wt_kernel_sources[i];
    return NULL;
}
