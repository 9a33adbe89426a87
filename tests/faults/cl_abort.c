/* An LD_PRELOAD stand-in for the OpenCL runtime running out of memory:
 * PoCL and LLVM then end the process ("LLVM ERROR: out of memory", an
 * uncaught std::bad_alloc) instead of returning an error. This shim does
 * the same, deterministically, at the call CL_ABORT_AT names: "build"
 * (clBuildProgram, the default) or "context" (clCreateContext). Used by
 * the catalogue (tests/extremes/run.sh) to check that the CLI's device
 * set-up, tried first in a child process, survives it. */
#define _GNU_SOURCE   /* RTLD_NEXT */
#define CL_TARGET_OPENCL_VERSION 120
#include <CL/cl.h>

#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int abort_at(const char *call)
{
    const char *at = getenv("CL_ABORT_AT");
    return strcmp(at != NULL && at[0] != '\0' ? at : "build", call) == 0;
}

static void die(void)
{
    fputs("LLVM ERROR: out of memory (tests/faults/cl_abort.c)\n", stderr);
    abort();
}

CL_API_ENTRY cl_int CL_API_CALL clBuildProgram(cl_program program, cl_uint num_devices,
                                               const cl_device_id *device_list,
                                               const char *options,
                                               void(CL_CALLBACK *notify)(cl_program, void *),
                                               void *user_data)
{
    cl_int (*real)(cl_program, cl_uint, const cl_device_id *, const char *,
                   void(CL_CALLBACK *)(cl_program, void *), void *);
    if (abort_at("build"))
        die();
    *(void **)&real = dlsym(RTLD_NEXT, "clBuildProgram");
    return real(program, num_devices, device_list, options, notify, user_data);
}

CL_API_ENTRY cl_context CL_API_CALL clCreateContext(
    const cl_context_properties *properties, cl_uint num_devices, const cl_device_id *devices,
    void(CL_CALLBACK *notify)(const char *, const void *, size_t, void *), void *user_data,
    cl_int *errcode_ret)
{
    cl_context (*real)(const cl_context_properties *, cl_uint, const cl_device_id *,
                       void(CL_CALLBACK *)(const char *, const void *, size_t, void *), void *,
                       cl_int *);
    if (abort_at("context"))
        die();
    *(void **)&real = dlsym(RTLD_NEXT, "clCreateContext");
    return real(properties, num_devices, devices, notify, user_data, errcode_ret);
}
