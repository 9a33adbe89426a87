/* The context: its detailed error message (lib/common/error.c) and the
 * OpenCL state it owns (lib/opencl/). */
#ifndef WT_CONTEXT_H
#define WT_CONTEXT_H

#include "wavetex.h"
#include <CL/cl.h>

#define WT_ERRMSG_CAP 8192
#define WT_PROGRAM_CACHE_CAP 16

typedef struct wt_program_entry {
    char key[256];          /* kernel file name + build options */
    cl_program program;
} wt_program_entry;

struct wt_context {
    char errmsg[WT_ERRMSG_CAP];
    /* OpenCL: opened lazily by wt_context_opencl(). */
    int cl_tried;           /* 1 once opening was attempted */
    wt_status cl_status;    /* result of that attempt, returned again */
    char cl_failure[512];   /* its message, so a repeated call says it again */
    wt_device_info device;
    cl_platform_id platform;
    cl_device_id device_id;
    cl_context cl_ctx;
    cl_command_queue queue;
    wt_program_entry programs[WT_PROGRAM_CACHE_CAP];
    int program_count;
    size_t wg_x, wg_y;      /* requested work-group size, 0 = runtime's */
};

/* Records a detailed message (printf style) on ctx (may be NULL) and returns
 * `status`, so a failure reads: return wt_fail(ctx, WT_ERR_SIZE, "...", ...). */
wt_status wt_fail(wt_context *ctx, wt_status status, const char *fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Clears the message at the start of a call that may fail. */
void wt_clear_error(wt_context *ctx);

#endif
