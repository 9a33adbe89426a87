/* OpenCL device discovery and selection, the context's queue and its program
 * cache. Everything here is opened lazily: creating a wt_context never calls
 * OpenCL, so the CPU path works on machines without any ICD. */
#include "common/context.h"
#include "common/d6.h"
#include "opencl/kernel_sources.h"
#include "opencl/device.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ocl-icd returns this (cl_khr_icd) when no vendor is installed. */
#define WT_CL_PLATFORM_NOT_FOUND_KHR (-1001)

#define WT_NO_PLATFORM_MSG "no OpenCL platform found (the CPU path still works)"

/* strncpy that always terminates (a long message is cut, by design). */
static void copy_trunc(char *dst, size_t cap, const char *src)
{
    size_t n = strlen(src);
    if (n >= cap)
        n = cap - 1;
    memcpy(dst, src, n);
    dst[n] = '\0';
}

/* ---- Error codes. */

const char *wt_cl_error_name(cl_int err)
{
    switch (err) {
#define E(code) case code: return #code;
    E(CL_SUCCESS)
    E(CL_DEVICE_NOT_FOUND)
    E(CL_DEVICE_NOT_AVAILABLE)
    E(CL_COMPILER_NOT_AVAILABLE)
    E(CL_MEM_OBJECT_ALLOCATION_FAILURE)
    E(CL_OUT_OF_RESOURCES)
    E(CL_OUT_OF_HOST_MEMORY)
    E(CL_PROFILING_INFO_NOT_AVAILABLE)
    E(CL_MEM_COPY_OVERLAP)
    E(CL_IMAGE_FORMAT_MISMATCH)
    E(CL_IMAGE_FORMAT_NOT_SUPPORTED)
    E(CL_BUILD_PROGRAM_FAILURE)
    E(CL_MAP_FAILURE)
    E(CL_MISALIGNED_SUB_BUFFER_OFFSET)
    E(CL_EXEC_STATUS_ERROR_FOR_EVENTS_IN_WAIT_LIST)
    E(CL_COMPILE_PROGRAM_FAILURE)
    E(CL_LINKER_NOT_AVAILABLE)
    E(CL_LINK_PROGRAM_FAILURE)
    E(CL_DEVICE_PARTITION_FAILED)
    E(CL_KERNEL_ARG_INFO_NOT_AVAILABLE)
    E(CL_INVALID_VALUE)
    E(CL_INVALID_DEVICE_TYPE)
    E(CL_INVALID_PLATFORM)
    E(CL_INVALID_DEVICE)
    E(CL_INVALID_CONTEXT)
    E(CL_INVALID_QUEUE_PROPERTIES)
    E(CL_INVALID_COMMAND_QUEUE)
    E(CL_INVALID_HOST_PTR)
    E(CL_INVALID_MEM_OBJECT)
    E(CL_INVALID_IMAGE_FORMAT_DESCRIPTOR)
    E(CL_INVALID_IMAGE_SIZE)
    E(CL_INVALID_SAMPLER)
    E(CL_INVALID_BINARY)
    E(CL_INVALID_BUILD_OPTIONS)
    E(CL_INVALID_PROGRAM)
    E(CL_INVALID_PROGRAM_EXECUTABLE)
    E(CL_INVALID_KERNEL_NAME)
    E(CL_INVALID_KERNEL_DEFINITION)
    E(CL_INVALID_KERNEL)
    E(CL_INVALID_ARG_INDEX)
    E(CL_INVALID_ARG_VALUE)
    E(CL_INVALID_ARG_SIZE)
    E(CL_INVALID_KERNEL_ARGS)
    E(CL_INVALID_WORK_DIMENSION)
    E(CL_INVALID_WORK_GROUP_SIZE)
    E(CL_INVALID_WORK_ITEM_SIZE)
    E(CL_INVALID_GLOBAL_OFFSET)
    E(CL_INVALID_EVENT_WAIT_LIST)
    E(CL_INVALID_EVENT)
    E(CL_INVALID_OPERATION)
    E(CL_INVALID_GL_OBJECT)
    E(CL_INVALID_BUFFER_SIZE)
    E(CL_INVALID_MIP_LEVEL)
    E(CL_INVALID_GLOBAL_WORK_SIZE)
    E(CL_INVALID_PROPERTY)
    E(CL_INVALID_IMAGE_DESCRIPTOR)
    E(CL_INVALID_COMPILER_OPTIONS)
    E(CL_INVALID_LINKER_OPTIONS)
    E(CL_INVALID_DEVICE_PARTITION_COUNT)
#undef E
    case WT_CL_PLATFORM_NOT_FOUND_KHR:
        return "CL_PLATFORM_NOT_FOUND_KHR";
    default:
        return "unknown CL error";
    }
}

static wt_status cl_status_of(cl_int err)
{
    switch (err) {
    case CL_SUCCESS:
        return WT_OK;
    case CL_OUT_OF_RESOURCES:
    case CL_MEM_OBJECT_ALLOCATION_FAILURE:
    case CL_OUT_OF_HOST_MEMORY:
        return WT_ERR_CL_RESOURCES;
    case CL_BUILD_PROGRAM_FAILURE:
        return WT_ERR_CL_BUILD;
    default:
        return WT_ERR_CL;
    }
}

wt_status wt_cl_check(wt_context *ctx, cl_int err, const char *what)
{
    if (err == CL_SUCCESS)
        return WT_OK;
    return wt_fail(ctx, cl_status_of(err), "%s failed: %s (%d)", what,
                   wt_cl_error_name(err), (int)err);
}

/* ---- Device enumeration. */

typedef struct dev_list {
    int count;
    cl_platform_id *platform;
    cl_device_id *device;
    wt_device_info *info;
} dev_list;

static void dev_list_free(dev_list *l)
{
    free(l->platform);
    free(l->device);
    free(l->info);
    memset(l, 0, sizeof *l);
}

/* Copies an info string of any length into `dst` (truncated to cap - 1);
 * clGet*Info rejects a short buffer outright, so ask for the size first. */
static cl_int platform_string(cl_platform_id p, cl_platform_info what, char *dst, size_t cap)
{
    size_t len = 0;
    char *tmp;
    cl_int err = clGetPlatformInfo(p, what, 0, NULL, &len);
    dst[0] = '\0';
    if (err != CL_SUCCESS)
        return err;
    tmp = malloc(len + 1);
    if (!tmp)
        return CL_OUT_OF_HOST_MEMORY;
    err = clGetPlatformInfo(p, what, len, tmp, NULL);
    if (err == CL_SUCCESS) {
        tmp[len] = '\0';
        snprintf(dst, cap, "%s", tmp);
    }
    free(tmp);
    return err;
}

/* Like platform_string; *whole (may be NULL) receives a malloc'd full copy. */
static cl_int device_string(cl_device_id d, cl_device_info what, char *dst, size_t cap,
                            char **whole)
{
    size_t len = 0;
    char *tmp;
    cl_int err = clGetDeviceInfo(d, what, 0, NULL, &len);
    if (dst && cap)
        dst[0] = '\0';
    if (whole)
        *whole = NULL;
    if (err != CL_SUCCESS)
        return err;
    tmp = malloc(len + 1);
    if (!tmp)
        return CL_OUT_OF_HOST_MEMORY;
    err = clGetDeviceInfo(d, what, len, tmp, NULL);
    if (err != CL_SUCCESS) {
        free(tmp);
        return err;
    }
    tmp[len] = '\0';
    if (dst && cap)
        snprintf(dst, cap, "%s", tmp);
    if (whole)
        *whole = tmp;
    else
        free(tmp);
    return CL_SUCCESS;
}

/* Whole-word search in a space-separated extension list. */
static int has_extension(const char *list, const char *ext)
{
    size_t n = strlen(ext);
    const char *p = list;
    while (p && (p = strstr(p, ext)) != NULL) {
        int starts = p == list || p[-1] == ' ';
        int ends = p[n] == '\0' || p[n] == ' ';
        if (starts && ends)
            return 1;
        p += n;
    }
    return 0;
}

static cl_int fill_info(cl_device_id d, wt_device_info *info)
{
    cl_device_type type = 0;
    cl_uint units = 0;
    cl_ulong mem = 0;
    size_t wg = 0;
    char *ext = NULL;
    cl_int err;

    err = device_string(d, CL_DEVICE_NAME, info->device_name, sizeof info->device_name, NULL);
    if (err == CL_SUCCESS)
        err = device_string(d, CL_DEVICE_VERSION, info->device_version,
                            sizeof info->device_version, NULL);
    if (err == CL_SUCCESS)
        err = device_string(d, CL_DRIVER_VERSION, info->driver_version,
                            sizeof info->driver_version, NULL);
    if (err == CL_SUCCESS)
        err = device_string(d, CL_DEVICE_EXTENSIONS, NULL, 0, &ext);
    if (err == CL_SUCCESS)
        err = clGetDeviceInfo(d, CL_DEVICE_TYPE, sizeof type, &type, NULL);
    if (err == CL_SUCCESS)
        err = clGetDeviceInfo(d, CL_DEVICE_MAX_COMPUTE_UNITS, sizeof units, &units, NULL);
    if (err == CL_SUCCESS)
        err = clGetDeviceInfo(d, CL_DEVICE_GLOBAL_MEM_SIZE, sizeof mem, &mem, NULL);
    if (err == CL_SUCCESS)
        err = clGetDeviceInfo(d, CL_DEVICE_MAX_WORK_GROUP_SIZE, sizeof wg, &wg, NULL);
    if (err == CL_SUCCESS) {
        /* A device may carry CL_DEVICE_TYPE_DEFAULT as well; name the real kind. */
        const char *t = (type & CL_DEVICE_TYPE_CPU)           ? "CPU"
                        : (type & CL_DEVICE_TYPE_GPU)         ? "GPU"
                        : (type & CL_DEVICE_TYPE_ACCELERATOR) ? "ACCEL"
                                                              : "OTHER";
        snprintf(info->type, sizeof info->type, "%s", t);
        info->has_fp64 = has_extension(ext, "cl_khr_fp64");
        info->compute_units = units > INT_MAX ? INT_MAX : (int)units;
        info->global_mem_bytes = (uint64_t)mem;
        info->max_work_group_size = wg;
    }
    free(ext);
    return err;
}

/* Every device of every platform, in platform order. ctx (may be NULL) gets
 * the message. Zero platforms or zero devices is WT_ERR_NO_OPENCL. */
static wt_status enumerate(wt_context *ctx, dev_list *out)
{
    cl_uint nplat = 0, p;
    cl_platform_id *plats = NULL;
    cl_int err;
    wt_status st = WT_OK;
    int skipped = 0;
    cl_int skipped_err = CL_SUCCESS;

    memset(out, 0, sizeof *out);
    err = clGetPlatformIDs(0, NULL, &nplat);
    if (err == WT_CL_PLATFORM_NOT_FOUND_KHR || (err == CL_SUCCESS && nplat == 0))
        return wt_fail(ctx, WT_ERR_NO_OPENCL, WT_NO_PLATFORM_MSG);
    if (err != CL_SUCCESS)
        return wt_cl_check(ctx, err, "clGetPlatformIDs");
    plats = calloc(nplat, sizeof *plats);
    if (!plats)
        return wt_fail(ctx, WT_ERR_OUT_OF_MEMORY, "out of memory listing %u OpenCL platforms",
                       (unsigned)nplat);
    err = clGetPlatformIDs(nplat, plats, NULL);
    if (err != CL_SUCCESS) {
        free(plats);
        return wt_cl_check(ctx, err, "clGetPlatformIDs");
    }

    for (p = 0; p < nplat && st == WT_OK; p++) {
        cl_uint ndev = 0, i;
        cl_device_id *devs;
        char pname[128];
        err = clGetDeviceIDs(plats[p], CL_DEVICE_TYPE_ALL, 0, NULL, &ndev);
        if (err != CL_SUCCESS || ndev == 0) {
            /* A platform without devices, or a broken one, must not hide the others. */
            if (err != CL_SUCCESS && err != CL_DEVICE_NOT_FOUND) {
                skipped++;
                skipped_err = err;
            }
            continue;
        }
        err = platform_string(plats[p], CL_PLATFORM_NAME, pname, sizeof pname);
        if (err != CL_SUCCESS) {
            st = wt_cl_check(ctx, err, "clGetPlatformInfo(CL_PLATFORM_NAME)");
            break;
        }
        devs = calloc(ndev, sizeof *devs);
        if (!devs) {
            st = wt_fail(ctx, WT_ERR_OUT_OF_MEMORY, "out of memory listing OpenCL devices");
            break;
        }
        err = clGetDeviceIDs(plats[p], CL_DEVICE_TYPE_ALL, ndev, devs, NULL);
        if (err != CL_SUCCESS) {
            free(devs);
            skipped++;
            skipped_err = err;
            continue;
        }
        {
            size_t total = (size_t)out->count + ndev;
            cl_platform_id *np = realloc(out->platform, total * sizeof *np);
            cl_device_id *nd;
            wt_device_info *ni;
            if (np)
                out->platform = np;
            nd = np ? realloc(out->device, total * sizeof *nd) : NULL;
            if (nd)
                out->device = nd;
            ni = nd ? realloc(out->info, total * sizeof *ni) : NULL;
            if (!ni) {
                free(devs);
                st = wt_fail(ctx, WT_ERR_OUT_OF_MEMORY, "out of memory listing OpenCL devices");
                break;
            }
            out->info = ni;
        }
        for (i = 0; i < ndev; i++) {
            int k = out->count;
            wt_device_info *info = &out->info[k];
            memset(info, 0, sizeof *info);
            err = fill_info(devs[i], info);
            if (err != CL_SUCCESS) {
                char what[320];
                snprintf(what, sizeof what, "querying OpenCL device %u of platform %u (%s)",
                         (unsigned)i, (unsigned)p, pname);
                st = wt_cl_check(ctx, err, what);
                break;
            }
            info->index = k;
            info->platform_index = (int)p;
            snprintf(info->platform_name, sizeof info->platform_name, "%s", pname);
            out->platform[k] = plats[p];
            out->device[k] = devs[i];
            out->count++;
        }
        free(devs);
    }
    free(plats);
    if (st == WT_OK && out->count == 0) {
        if (skipped)
            st = wt_fail(ctx, WT_ERR_NO_OPENCL,
                         "no OpenCL device found on %u platform(s); %d platform(s) failed "
                         "clGetDeviceIDs, last with %s (%d) (the CPU path still works)",
                         (unsigned)nplat, skipped, wt_cl_error_name(skipped_err),
                         (int)skipped_err);
        else
            st = wt_fail(ctx, WT_ERR_NO_OPENCL,
                         "no OpenCL device found on %u platform(s) (the CPU path still works)",
                         (unsigned)nplat);
    }
    if (st != WT_OK)
        dev_list_free(out);
    return st;
}

wt_status wt_opencl_devices(wt_device_info *infos, int capacity, int *count)
{
    dev_list l;
    wt_status st;
    int i;
    if (!count)
        return WT_ERR_NULL;
    *count = 0;
    if (capacity < 0)
        return WT_ERR_INVALID_ARGUMENT;
    if (capacity > 0 && !infos)
        return WT_ERR_NULL;
    st = enumerate(NULL, &l);
    if (st != WT_OK)
        return st;
    for (i = 0; i < l.count && i < capacity; i++)
        infos[i] = l.info[i];
    *count = l.count;
    dev_list_free(&l);
    return WT_OK;
}

/* ---- Selection by WAVETEX_DEVICE. */

static int contains_nocase(const char *hay, const char *needle)
{
    size_t n = strlen(needle), i;
    if (n == 0)
        return 1;
    for (; *hay; hay++) {
        for (i = 0; i < n && hay[i]; i++)
            if (tolower((unsigned char)hay[i]) != tolower((unsigned char)needle[i]))
                break;
        if (i == n)
            return 1;
    }
    return 0;
}

/* WAVETEX_DEVICE is read by the rule of every wavetex environment variable
 * (docs/cli.md, "Environment"): its value less leading and trailing white
 * space, none left meaning unset; an index is then decimal digits alone. */
static int parse_index(const char *s, long *out)
{
    const char *d;
    long v;
    for (d = s; *d; d++)
        if (!isdigit((unsigned char)*d))
            return 0;
    if (d == s)
        return 0;
    errno = 0;
    v = strtol(s, NULL, 10);
    *out = errno == ERANGE ? LONG_MAX : v;
    return 1;
}

/* `env` less its leading and trailing white space, into buf: 1, or 0 when
 * that leaves nothing, -1 when it is longer than buf holds (no device or
 * platform name is that long: it matches none). */
static int env_trimmed(const char *env, char *buf, size_t cap)
{
    size_t n;
    while (isspace((unsigned char)*env))
        env++;
    n = strlen(env);
    while (n > 0 && isspace((unsigned char)env[n - 1]))
        n--;
    if (n >= cap)
        return -1;
    memcpy(buf, env, n);
    buf[n] = '\0';
    return n > 0;
}

static wt_status not_found(wt_context *ctx, const dev_list *l, const char *want)
{
    char list[WT_ERRMSG_CAP / 2];
    size_t used = 0;
    int i;
    list[0] = '\0';
    for (i = 0; i < l->count && used < sizeof list; i++) {
        int n = snprintf(list + used, sizeof list - used, "%s%d: %s (%s) [%s]",
                         i ? "; " : "", i, l->info[i].device_name,
                         l->info[i].platform_name, l->info[i].type);
        if (n < 0)
            break;
        used += (size_t)n;
    }
    return wt_fail(ctx, WT_ERR_DEVICE_NOT_FOUND,
                   "WAVETEX_DEVICE=\"%s\" matches no OpenCL device (give an index or part "
                   "of a device or platform name); devices: %s",
                   want, list);
}

static wt_status select_device(wt_context *ctx, const dev_list *l, int *chosen)
{
    const char *env = getenv("WAVETEX_DEVICE");
    char want[256];
    long idx;
    int i, got = env ? env_trimmed(env, want, sizeof want) : 0;
    if (got < 0)
        return not_found(ctx, l, env);
    if (got == 0) {
        for (i = 0; i < l->count; i++)
            if (strcmp(l->info[i].type, "CPU") == 0) {
                *chosen = i;
                return WT_OK;
            }
        *chosen = 0;
        return WT_OK;
    }
    if (parse_index(want, &idx)) {
        if (idx < 0 || idx >= l->count)
            return not_found(ctx, l, want);
        *chosen = (int)idx;
        return WT_OK;
    }
    for (i = 0; i < l->count; i++)
        if (contains_nocase(l->info[i].device_name, want) ||
            contains_nocase(l->info[i].platform_name, want)) {
            *chosen = i;
            return WT_OK;
        }
    return not_found(ctx, l, want);
}

/* ---- The context's OpenCL state. */

static wt_status open_device(wt_context *ctx)
{
    dev_list l;
    int chosen = 0;
    cl_int err;
    wt_status st = enumerate(ctx, &l);
    if (st != WT_OK)
        return st;
    st = select_device(ctx, &l, &chosen);
    if (st == WT_OK) {
        cl_context_properties props[3];
        props[0] = CL_CONTEXT_PLATFORM;
        props[1] = (cl_context_properties)l.platform[chosen];
        props[2] = 0;
        ctx->device = l.info[chosen];
        ctx->platform = l.platform[chosen];
        ctx->device_id = l.device[chosen];
        ctx->cl_ctx = clCreateContext(props, 1, &ctx->device_id, NULL, NULL, &err);
        if (err == CL_SUCCESS && !ctx->cl_ctx)
            err = CL_INVALID_CONTEXT;
        if (err != CL_SUCCESS) {
            ctx->cl_ctx = NULL;
            st = wt_cl_check(ctx, err, "clCreateContext");
        }
    }
    if (st == WT_OK) {
        /* Profiling: the warp reports transfer and kernel times. */
        ctx->queue = clCreateCommandQueue(ctx->cl_ctx, ctx->device_id,
                                          CL_QUEUE_PROFILING_ENABLE, &err);
        if (err == CL_SUCCESS && !ctx->queue)
            err = CL_INVALID_COMMAND_QUEUE;
        if (err != CL_SUCCESS) {
            ctx->queue = NULL;
            st = wt_cl_check(ctx, err, "clCreateCommandQueue");
        }
    }
    if (st != WT_OK && st != WT_ERR_DEVICE_NOT_FOUND) {
        /* Say which device failed; the CL error text is already in errmsg. */
        char tmp[WT_ERRMSG_CAP];
        snprintf(tmp, sizeof tmp, "%s", ctx->errmsg);
        wt_fail(ctx, st, "%s (device %d: %s, %s)", tmp, chosen,
                l.count ? l.info[chosen].device_name : "?",
                l.count ? l.info[chosen].platform_name : "?");
    }
    dev_list_free(&l);
    return st;
}

wt_status wt_context_opencl(wt_context *ctx)
{
    wt_status st;
    if (!ctx)
        return WT_ERR_NULL;
    if (ctx->cl_tried) {
        if (ctx->cl_status != WT_OK)
            return wt_fail(ctx, ctx->cl_status, "%s", ctx->cl_failure);
        return WT_OK;
    }
    wt_clear_error(ctx);
    st = open_device(ctx);
    if (st != WT_OK) {
        /* Keep nothing half-open; the failure itself is remembered below. */
        wt_context_release_opencl(ctx);
        memset(&ctx->device, 0, sizeof ctx->device);
        copy_trunc(ctx->cl_failure, sizeof ctx->cl_failure, ctx->errmsg);
    }
    ctx->cl_tried = 1;
    ctx->cl_status = st;
    return st;
}

wt_status wt_context_device(const wt_context *ctx, wt_device_info *info)
{
    if (!ctx || !info)
        return WT_ERR_NULL;
    if (!ctx->cl_tried)
        return WT_ERR_INVALID_ARGUMENT; /* wt_context_opencl was never called */
    if (ctx->cl_status != WT_OK)
        return ctx->cl_status;
    *info = ctx->device;
    return WT_OK;
}

wt_status wt_context_set_work_group(wt_context *ctx, size_t lx, size_t ly)
{
    if (!ctx)
        return WT_ERR_NULL;
    wt_clear_error(ctx);
    if ((lx == 0) != (ly == 0))
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT,
                       "work-group size %zu x %zu: give both sides, or 0 x 0 for the "
                       "runtime's choice", lx, ly);
    if (lx > WT_MAX_SIDE || ly > WT_MAX_SIDE)
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT,
                       "work-group size %zu x %zu: a side exceeds %zu", lx, ly,
                       (size_t)WT_MAX_SIDE);
    ctx->wg_x = lx;
    ctx->wg_y = ly;
    return WT_OK;
}

void wt_context_release_opencl(wt_context *ctx)
{
    int i;
    if (!ctx)
        return;
    for (i = 0; i < ctx->program_count; i++) {
        if (ctx->programs[i].program)
            clReleaseProgram(ctx->programs[i].program);
        ctx->programs[i].program = NULL;
        ctx->programs[i].key[0] = '\0';
    }
    ctx->program_count = 0;
    if (ctx->queue)
        clReleaseCommandQueue(ctx->queue);
    if (ctx->cl_ctx)
        clReleaseContext(ctx->cl_ctx);
    ctx->queue = NULL;
    ctx->cl_ctx = NULL;
    ctx->device_id = NULL;
    ctx->platform = NULL;
    ctx->cl_tried = 0;
    ctx->cl_status = WT_OK;
    ctx->cl_failure[0] = '\0';
}

/* ---- Program cache. */

#define WT_STR_(x) #x
#define WT_STR(x) WT_STR_(x)

/* The D6 constants, spelled exactly as in lib/common/d6.h, ahead of every kernel
 * source so the numbers live in one place. `#line 1` keeps the build log's
 * line numbers those of the .cl file. */
static const char d6_prelude[] =
    "#define WT_D6_A " WT_STR(WT_D6_A) "\n"
    "#define WT_D6_B " WT_STR(WT_D6_B) "\n"
    "#define WT_D6_B1 " WT_STR(WT_D6_B1) "\n"
    "#define WT_D6_G " WT_STR(WT_D6_G) "\n"
    "#define WT_D6_G1 " WT_STR(WT_D6_G1) "\n"
    "#define WT_D6_D " WT_STR(WT_D6_D) "\n"
    "#define WT_D6_Z " WT_STR(WT_D6_Z) "\n"
    "#define WT_D6_ZINV " WT_STR(WT_D6_ZINV) "\n"
    "#line 1\n";

/* Records "<head>; build log:\n<log>" (log truncated to what errmsg holds). */
static wt_status fail_with_log(wt_context *ctx, wt_status st, cl_program prog,
                               const char *head)
{
    size_t len = 0;
    char *log = NULL;
    if (clGetProgramBuildInfo(prog, ctx->device_id, CL_PROGRAM_BUILD_LOG, 0, NULL, &len) ==
            CL_SUCCESS &&
        len > 0) {
        log = malloc(len + 1);
        if (log && clGetProgramBuildInfo(prog, ctx->device_id, CL_PROGRAM_BUILD_LOG, len, log,
                                         NULL) == CL_SUCCESS)
            log[len] = '\0';
        else {
            free(log);
            log = NULL;
        }
    }
    st = wt_fail(ctx, st, "%s; build log:\n%s", head, log ? log : "(no build log)");
    free(log);
    return st;
}

wt_status wt_cl_program(wt_context *ctx, const char *kernel_file, const char *extra_options,
                        cl_program *out)
{
    const wt_kernel_source *src;
    char key[sizeof ctx->programs[0].key];
    char options[sizeof ctx->programs[0].key + 32];
    const char *texts[2];
    size_t lengths[2];
    cl_program prog;
    cl_int err;
    int i, n;

    if (!ctx || !kernel_file || !out)
        return wt_fail(ctx, WT_ERR_NULL, "wt_cl_program: NULL argument");
    *out = NULL;
    if (!extra_options)
        extra_options = "";
    if (!ctx->cl_ctx)
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT,
                       "wt_cl_program(%s): OpenCL is not open on this context", kernel_file);
    n = snprintf(key, sizeof key, "%s|%s", kernel_file, extra_options);
    if (n < 0 || (size_t)n >= sizeof key)
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT,
                       "wt_cl_program(%s): options too long for the program cache (%zu bytes "
                       "at most): %s", kernel_file, sizeof key - 2 - strlen(kernel_file),
                       extra_options);
    for (i = 0; i < ctx->program_count; i++)
        if (strcmp(ctx->programs[i].key, key) == 0) {
            *out = ctx->programs[i].program;
            return WT_OK;
        }
    if (ctx->program_count >= WT_PROGRAM_CACHE_CAP)
        return wt_fail(ctx, WT_ERR_CL_RESOURCES,
                       "program cache full (%d programs) building %s with '%s'",
                       WT_PROGRAM_CACHE_CAP, kernel_file, extra_options);
    src = wt_kernel_find(kernel_file);
    if (!src)
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT, "no embedded OpenCL kernel file named '%s'",
                       kernel_file);
    snprintf(options, sizeof options, "-cl-std=CL1.2 -Werror %s", extra_options);

    texts[0] = d6_prelude;
    lengths[0] = sizeof d6_prelude - 1;
    texts[1] = src->text;
    lengths[1] = src->length;
    prog = clCreateProgramWithSource(ctx->cl_ctx, 2, texts, lengths, &err);
    if (err != CL_SUCCESS || !prog) {
        char what[320];
        snprintf(what, sizeof what, "clCreateProgramWithSource(%s)", kernel_file);
        return wt_cl_check(ctx, err != CL_SUCCESS ? err : CL_INVALID_PROGRAM, what);
    }
    err = clBuildProgram(prog, 1, &ctx->device_id, options, NULL, NULL);
    if (err != CL_SUCCESS) {
        char head[1024];
        /* Anything but exhaustion (CL_INVALID_BUILD_OPTIONS too) is a build failure. */
        wt_status st = cl_status_of(err) == WT_ERR_CL_RESOURCES ? WT_ERR_CL_RESOURCES
                                                                : WT_ERR_CL_BUILD;
        snprintf(head, sizeof head, "building %s for %s with options '%s' failed: %s (%d)",
                 kernel_file, ctx->device.device_name, options, wt_cl_error_name(err),
                 (int)err);
        st = fail_with_log(ctx, st, prog, head);
        clReleaseProgram(prog);
        return st;
    }
    snprintf(ctx->programs[ctx->program_count].key, sizeof ctx->programs[0].key, "%s", key);
    ctx->programs[ctx->program_count].program = prog;
    ctx->program_count++;
    *out = prog;
    return WT_OK;
}
