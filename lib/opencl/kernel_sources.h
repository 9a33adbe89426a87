/* OpenCL kernel sources, embedded at build time from the kernels folder. */
#ifndef WT_KERNELS_H
#define WT_KERNELS_H
#include <stddef.h>

typedef struct wt_kernel_source {
    const char *name;   /* file name, e.g. "dwt.cl" */
    const char *text;   /* NUL-terminated copy of the file */
    size_t length;      /* bytes, without the NUL */
} wt_kernel_source;

extern const wt_kernel_source wt_kernel_sources[];
extern const size_t wt_kernel_source_count;

/* The source named `name`, or NULL. */
const wt_kernel_source *wt_kernel_find(const char *name);

#endif
