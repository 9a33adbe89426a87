/* Internal OpenCL helpers shared by the device back ends (lib/opencl/device.c). */
#ifndef WT_OPENCL_INTERNAL_H
#define WT_OPENCL_INTERNAL_H

#include "common/context.h"

/* Name of a CL error code, e.g. "CL_OUT_OF_RESOURCES"; "unknown CL error" otherwise. */
const char *wt_cl_error_name(cl_int err);

/* WT_OK for CL_SUCCESS; otherwise records "<what> failed: <NAME> (<code>)" and
 * maps resource exhaustion to WT_ERR_CL_RESOURCES, a build failure to
 * WT_ERR_CL_BUILD and everything else to WT_ERR_CL. */
wt_status wt_cl_check(wt_context *ctx, cl_int err, const char *what);

/* The program built from the embedded kernel file `kernel_file` with options
 * "-cl-std=CL1.2 -Werror " + extra_options (may be NULL), from the context's
 * cache or built now. Every program also sees the D6 constants of lib/common/d6.h as
 * WT_D6_* macros. On a build failure the message holds the build log. The
 * context owns the program: do not release it. wt_context_opencl must have
 * succeeded. */
wt_status wt_cl_program(wt_context *ctx, const char *kernel_file,
                        const char *extra_options, cl_program *out);

/* Releases everything OpenCL the context holds. */
void wt_context_release_opencl(wt_context *ctx);

#endif
