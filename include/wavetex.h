/*
 * wavetex: space-variant texture resampling by the wavelet method of
 * Borac & Fiume ("Wavelet Based Texture Resampling").
 *
 * Public C ABI. Every call returns a wt_status; detailed messages (a file
 * name, an OpenCL build log) are kept on the wt_context and read with
 * wt_context_errmsg(). The library never prints.
 *
 * Conventions (see docs/math.md for the full statement):
 *   - images are row-major, x (column) fastest; channels interleaved in pixel
 *     buffers, one plane per call in the transform functions;
 *   - D6 = Daubechies with 3 vanishing moments, orthonormal, periodic boundary;
 *   - coefficient k of a level-j block is <x, phi_{j,k}> with phi_{j,k}
 *     supported on [2^j k, 2^j (k + 5)] ("natural" indexing);
 *   - the plain transforms (wt_dwt*) take a level along an axis while its
 *     size is even and >= 6, and min(levels_x, levels_y) levels in 2-D; a
 *     texture takes a level while each side halved rounding up is >= 6, a
 *     level of an odd side keeping its length (docs/math.md, section 6);
 *   - Mallat layout: coarsest s block top-left; at level j (block w_j x h_j)
 *     v = psi(x)phi(y) at [w_j, 2w_j) x [0, h_j), h = phi(x)psi(y) at
 *     [0, w_j) x [h_j, 2h_j), d = psi(x)psi(y) at [w_j, 2w_j) x [h_j, 2h_j).
 */
#ifndef WAVETEX_H
#define WAVETEX_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#if defined(WT_BUILDING_LIBRARY) && defined(__GNUC__)
#define WT_API __attribute__((visibility("default")))
#else
#define WT_API
#endif

/* ---- Threads and ownership.
 *
 * The library needs no set-up, and the only lock it takes on a caller's
 * object is a texture's own: what may run at once follows from what each
 * object holds.
 *
 * Context: not thread-safe. Calls given a ctx read and write it unlocked:
 * its message buffer (cleared at the start of most calls, written on
 * failure), and for OpenCL the device it opens on first use, its one
 * command queue and its program cache. Calls on one context must not
 * overlap, wt_context_errmsg and wt_context_device included: use one
 * context per thread, or serialise the calls. A context holds nothing
 * thread-specific, so it may be handed from thread to thread. Where a call
 * accepts ctx = NULL (wt_dwt2d, wt_texture_create and wt_warp on the CPU;
 * wt_texture_compress, wt_mapping_*) nothing is shared through it and the
 * detailed message is dropped.
 *
 * Texture: the calls that take a const wt_texture * (wt_warp,
 * wt_texture_get_info, wt_texture_band, wt_texture_reconstruct) may run at
 * once on one texture, from any threads, each with its own context (or
 * NULL). What they build on first need (the decomposition, the interp
 * method's pyramids and their levels, the MIP pyramid) is built under the
 * texture's mutex and kept until the texture is compressed or freed.
 * wt_texture_compress and wt_texture_free need the texture to themselves:
 * no other call on it may be running (compress replaces the CRS matrices
 * and frees the pyramids that warps in flight read without the lock).
 *
 * Calls that touch no object (wt_version_*, wt_status_*, wt_dwt_levels_*,
 * wt_dwt1d, wt_projection*, wt_crs_*, wt_psnr, wt_texture_levels_max, the
 * *_defaults, wt_warp_params_set_tol, wt_prefilter_*, wt_method_name) use
 * only their arguments and may run at once from any threads, on buffers
 * no other thread is writing. wt_mapping_* are the same, but a failure
 * writes ctx's message.
 *
 * Ownership: an object is allocated by its create call and freed by its
 * free call only (both frees accept NULL). What a call returns into an
 * object (wt_context_errmsg, wt_texture_band) is the object's: never free
 * it. The strings of wt_status_string, wt_status_name, wt_prefilter_name,
 * wt_method_name and wt_version_string are static. The caller's buffers
 * and structs stay the caller's: no call keeps a pointer to one after it
 * returns (wt_texture_create copies the pixels; wt_warp copies the mapping,
 * prefilter and parameters, and follows their callbacks and `user`
 * pointers during the call only). A texture keeps no pointer to a context:
 * either may be freed first. What the library keeps lives on its objects:
 * a texture's lazily built representations (until it is compressed or
 * freed), a context's OpenCL device, queue and programs (until it is
 * freed).
 *
 * Warp threads: wt_warp starts its worker threads (wt_warp_params.threads)
 * and joins them before it returns; the calling thread works as one of
 * them. The mapping's and prefilter's callbacks are called on the workers
 * and the calling thread, at once unless threads = 1, so they must be safe
 * to call concurrently with the same `user`. The progress callback is
 * called on the calling thread only, between tiles, while no worker runs
 * (the OpenCL device may still be busy on ctx's queue). No callback may
 * pass the warp's ctx to a call or compress or free its texture; other
 * calls follow the rules above. */

/* The one place the version is set: the Makefile reads these three lines
 * for the soname (libwavetex.so.MAJOR) and the pkg-config file's Version,
 * and WT_VERSION_STRING is made from them. */
#define WT_VERSION_MAJOR 1
#define WT_VERSION_MINOR 0
#define WT_VERSION_PATCH 0
#define WT_VERSION_STR_(x) #x
#define WT_VERSION_XSTR_(x) WT_VERSION_STR_(x)
/* "MAJOR.MINOR.PATCH", a string literal. */
#define WT_VERSION_STRING                                                     \
    WT_VERSION_XSTR_(WT_VERSION_MAJOR) "." WT_VERSION_XSTR_(WT_VERSION_MINOR) \
    "." WT_VERSION_XSTR_(WT_VERSION_PATCH)
/* Encoded as MAJOR * 10000 + MINOR * 100 + PATCH. */
#define WT_VERSION_NUMBER \
    (WT_VERSION_MAJOR * 10000 + WT_VERSION_MINOR * 100 + WT_VERSION_PATCH)

/* "1.0.0": the version of the library actually loaded. */
WT_API const char *wt_version_string(void);
WT_API int wt_version_number(void);

/* ---- Status codes: one table, the enum and the messages both come from it. */
#define WT_STATUS_MAP(X)                                                      \
    X(OK, "success")                                                          \
    X(ERR_INVALID_ARGUMENT, "invalid argument")                               \
    X(ERR_NULL, "a required pointer is NULL")                                 \
    X(ERR_SIZE, "invalid or unsupported size")                                \
    X(ERR_NON_FINITE, "input contains NaN or infinity")                       \
    X(ERR_OUT_OF_MEMORY, "out of memory")                                     \
    X(ERR_IO, "file could not be read or written")                            \
    X(ERR_FORMAT, "unsupported or corrupt file")                              \
    X(ERR_NO_OPENCL, "no OpenCL platform or device available")                \
    X(ERR_DEVICE_NOT_FOUND, "WAVETEX_DEVICE matches no OpenCL device")        \
    X(ERR_NO_FP64, "the OpenCL device has no double precision")               \
    X(ERR_CL_BUILD, "OpenCL program build failed")                            \
    X(ERR_CL_RESOURCES, "OpenCL device out of resources")                     \
    X(ERR_CL, "OpenCL call failed")                                           \
    X(ERR_RANGE, "values beyond the range the computation can store")

#define WT_STATUS_ENUM_ENTRY(name, msg) WT_##name,
typedef enum wt_status {
    WT_STATUS_MAP(WT_STATUS_ENUM_ENTRY)
    WT_STATUS_COUNT
} wt_status;
#undef WT_STATUS_ENUM_ENTRY

/* Short static message for a status; "unknown status" for values out of range. */
WT_API const char *wt_status_string(wt_status status);
/* The enum name without prefix, e.g. "ERR_SIZE". */
WT_API const char *wt_status_name(wt_status status);

/* ---- Small enums shared by the calls below. */
typedef enum wt_precision { WT_PRECISION_FLOAT = 0, WT_PRECISION_DOUBLE = 1 } wt_precision;
typedef enum wt_backend { WT_BACKEND_CPU = 0, WT_BACKEND_OPENCL = 1 } wt_backend;
typedef enum wt_direction { WT_FORWARD = 0, WT_INVERSE = 1 } wt_direction;
/* How the texture continues outside [0, w) x [0, h). Periodic and mirror are
 * decomposed as periodic images (mirror: the 2w x 2h symmetric extension);
 * clamp repeats the edge texels, border is a constant colour (warp params);
 * both decompose the texture itself periodically. */
typedef enum wt_wrap {
    WT_WRAP_PERIODIC = 0,
    WT_WRAP_MIRROR = 1,
    WT_WRAP_CLAMP = 2,
    WT_WRAP_BORDER = 3
} wt_wrap;
/* How texel values become a function on the plane (docs/resampling.md):
 * TEXEL = the texel-centre model, sum_i T_i delta(u - c_i) (the `direct`
 * method, EWA, ImageMagick); D6 = the paper's D6 reconstruction from the
 * Eq. (8) coefficients (the `direct-d6` method). */
typedef enum wt_texel_model { WT_MODEL_TEXEL = 0, WT_MODEL_D6 = 1 } wt_texel_model;
typedef enum wt_subband {
    WT_SUBBAND_S = 0, /* scaling (average) coefficients, coarsest level only */
    WT_SUBBAND_H = 1, /* phi(x) psi(y): horizontal edges */
    WT_SUBBAND_V = 2, /* psi(x) phi(y): vertical edges */
    WT_SUBBAND_D = 3  /* psi(x) psi(y): diagonal */
} wt_subband;

#define WT_MAX_LEVELS 30
/* Pass as `levels` for "as many as the size allows". */
#define WT_LEVELS_MAX (-1)
/* Largest accepted image side and pixel count (guards size arithmetic). */
#define WT_MAX_SIDE ((size_t)1 << 20)
#define WT_MAX_PIXELS ((size_t)1 << 28)

/* ---- Context: owns the OpenCL platform/device/queue, a program cache and
 * the detailed message of the last failed call made with it. Creating a
 * context never touches OpenCL; the device is opened on first use or by
 * wt_context_opencl().
 * Thread safety: none; one call on a context at a time (see Threads and
 * ownership). */
typedef struct wt_context wt_context;

WT_API wt_status wt_context_create(wt_context **out);
/* Ownership: frees the context and its OpenCL objects; call it after every
 * call on ctx has returned. Textures do not need the context to live. */
WT_API void wt_context_free(wt_context *ctx); /* accepts NULL */
/* Detailed message of the last failure on this context ("" when none).
 * Ownership: points into ctx (a static "" for NULL): valid until
 * wt_context_free, rewritten by the next call on ctx, so copy it first. */
WT_API const char *wt_context_errmsg(const wt_context *ctx);

/* Opens the OpenCL device chosen by WAVETEX_DEVICE (an index into the list of
 * wt_opencl_devices, or a case-insensitive substring of the device or platform
 * name; default: the first CPU device, else the first device). Idempotent.
 * WT_ERR_NO_OPENCL when there is no platform at all: the CPU path still works.
 * Thread safety: reads WAVETEX_DEVICE with getenv() on the first open: do
 * not change the environment from another thread meanwhile. */
WT_API wt_status wt_context_opencl(wt_context *ctx);

typedef struct wt_device_info {
    int index;               /* position in the global list */
    int platform_index;
    char platform_name[128];
    char device_name[128];
    char device_version[128];
    char driver_version[64];
    char type[8];            /* "CPU", "GPU", "ACCEL", "OTHER" */
    int has_fp64;
    int compute_units;
    uint64_t global_mem_bytes;
    size_t max_work_group_size;
    uint64_t reserved[8];   /* zero; room to grow (docs/abi.md, "Growing a struct") */
} wt_device_info;

/* Fills up to `capacity` entries for every OpenCL device of every platform;
 * *count receives the total found. Zero devices is WT_ERR_NO_OPENCL.
 * Thread safety: takes no context and keeps nothing; any thread. */
WT_API wt_status wt_opencl_devices(wt_device_info *infos, int capacity, int *count);
/* The device this context opened (wt_context_opencl must have succeeded),
 * copied into *info. */
WT_API wt_status wt_context_device(const wt_context *ctx, wt_device_info *info);

/* Work-group size for the kernels: 0 x 0 lets the runtime choose (the
 * default). The transform kernels use lx x ly; the 1-D merge kernel uses
 * lx * ly. Sizes that do not suit a launch fall back to the runtime's. */
WT_API wt_status wt_context_set_work_group(wt_context *ctx, size_t lx, size_t ly);

/* ---- Level rule. */
/* Levels that a 1-D length n allows: a level is taken while n is even and >= 6. */
WT_API int wt_dwt_levels_1d(size_t n);
/* min(levels_1d(width), levels_1d(height)). */
WT_API int wt_dwt_levels_2d(size_t width, size_t height);

/* ---- Plain periodic D6 transforms (lifting), in place, Mallat layout.
 * `data` is float* or double* per `precision`. `levels` is a count, or
 * WT_LEVELS_MAX; more levels than the rule allows is WT_ERR_INVALID_ARGUMENT.
 * The inverse expects the same `levels`. No Eq. (8) projection here. */
WT_API wt_status wt_dwt1d(wt_precision precision, wt_direction direction,
                          void *data, size_t n, int levels);
/* ctx may be NULL for WT_BACKEND_CPU; it receives detailed messages.
 * Thread safety: a call on ctx when given one (OpenCL: its queue). */
WT_API wt_status wt_dwt2d(wt_context *ctx, wt_backend backend, wt_precision precision,
                          wt_direction direction, void *plane, size_t width,
                          size_t height, int levels);

/* ---- Initial projection, paper Eq. (8), periodic, separable, double:
 * forward  T0[k] = sum_n T(k + n) phi(n)   (pixel samples -> V0 coefficients)
 * inverse  its exact inverse (a circulant solve), coefficients -> samples. */
WT_API wt_status wt_projection(wt_direction direction, double *plane,
                               size_t width, size_t height);
WT_API wt_status wt_projection_1d(wt_direction direction, double *x, size_t n);

/* ---- Sparse CRS matrix (paper section 4). Rows are y, columns x.
 * row_ptr is indexed by (row - start_row): row r's entries are
 * [row_ptr[r - start_row], row_ptr[r - start_row + 1]); the last element
 * row_ptr[end_row - start_row + 1] == nnz is the end marker Fig. 1 reads.
 * vals holds `channels` floats per entry, the channels of one position
 * together. An empty matrix has nnz == 0 and end_row == start_row - 1. */
typedef struct wt_crs {
    int32_t rows, cols;
    int32_t start_row, end_row;
    int32_t channels;
    int32_t nnz;
    int32_t *row_ptr;
    int32_t *col_ind;
    float *vals;
} wt_crs;

/* Index of the first entry of `row` with col_ind >= col, found by binary
 * search (O(log n)); equals the row's end index when there is none. A NULL
 * matrix is empty: 0. */
WT_API int32_t wt_crs_row_lower_bound(const wt_crs *m, int32_t row, int32_t col);
/* Bytes a CRS matrix occupies (arrays plus header); 0 for NULL. */
WT_API size_t wt_crs_bytes(const wt_crs *m);

/* ---- Texture: float pixels, 1-4 channels, any size >= 1 x 1. */
typedef struct wt_texture wt_texture;

typedef struct wt_texture_params {
    wt_wrap wrap;      /* periodic (default) or mirror: mirror decomposes the
                          symmetric 2w x 2h extension periodically */
    int levels;        /* WT_LEVELS_MAX (default) or a count */
    int project;       /* 1 (default): apply Eq. (8); 0: pixels are V0 coefficients */
    wt_backend backend; /* where the decomposition runs (double precision):
                           WT_BACKEND_CPU (default) or WT_BACKEND_OPENCL, which
                           needs a ctx and a device with fp64 */
    uint64_t reserved[6];   /* zero; room to grow (docs/abi.md, "Growing a struct") */
} wt_texture_params;

WT_API void wt_texture_params_defaults(wt_texture_params *params); /* NULL: no-op */

/* pixels: width*height*channels floats, interleaved, row-major. Non-finite
 * pixels are rejected (WT_ERR_NON_FINITE, message names the first one).
 * Ownership: the pixels are copied (free them when it returns); ctx only
 * receives messages and, for WT_BACKEND_OPENCL, runs the decomposition
 * now: the texture keeps no pointer to it. */
WT_API wt_status wt_texture_create(wt_context *ctx, const float *pixels, size_t width,
                                   size_t height, int channels,
                                   const wt_texture_params *params, wt_texture **out);
/* Thread safety: no other call on tex (a warp included) may be running. */
WT_API void wt_texture_free(wt_texture *tex); /* accepts NULL */
/* The most levels wt_texture_create allows for a width x height texture
 * with this wrap: the texture's level rule (a level while each side of the
 * period, halved rounding up, is >= 6; the smaller count of the two axes)
 * applied to the represented period (the texture itself, or its 2w x 2h
 * symmetric extension for mirror), which is stored in *period_w, *period_h
 * when they are not NULL. Any size has them: a level of an odd side keeps
 * its length (docs/math.md, section 6). -1 for an unknown wrap, or where
 * the period would exceed SIZE_MAX (then *period_w, *period_h are left). */
WT_API int wt_texture_levels_max(size_t width, size_t height, wt_wrap wrap, size_t *period_w,
                                 size_t *period_h);

typedef struct wt_texture_info {
    size_t width, height;        /* of the input */
    size_t period_w, period_h;   /* of the represented periodic image */
    int channels;
    int levels;
    wt_wrap wrap;
    size_t coefficients;         /* positions in the full decomposition: the period's
                                    texels when its sides halve evenly at every
                                    level, more otherwise (docs/math.md) */
    size_t kept;                 /* positions stored in the CRS matrices */
    size_t bytes;                /* bytes of all CRS matrices */
    uint64_t reserved[7];   /* zero; room to grow (docs/abi.md, "Growing a struct") */
} wt_texture_info;

/* Builds the decomposition on first need (under the texture's lock), so a
 * call before sharing the texture leaves nothing of it to build later. */
WT_API wt_status wt_texture_get_info(const wt_texture *tex, wt_texture_info *info);

/* CRS of one level and subband: s exists at level == levels only, h/v/d at
 * 1..levels. Returns NULL otherwise. A texture with 0 levels has only s at 0.
 * Level j's matrices have the level's index periods as cols x rows: each
 * side of the period halved at every level where it is even, kept where odd.
 * Ownership: the matrix is the texture's, read-only: wt_texture_compress
 * replaces its arrays and wt_texture_free frees them. */
WT_API const wt_crs *wt_texture_band(const wt_texture *tex, int level, wt_subband band);

/* Compression of the stored representation, always from the full decomposition
 * (so it can be redone at another budget). Magnitude of a position = L2 norm
 * over its channels. */
typedef enum wt_compress_mode {
    WT_KEEP_ALL = 0,       /* every non-zero position */
    WT_KEEP_COUNT = 1,     /* exactly min(keep_count, coefficients) largest */
    WT_KEEP_FRACTION = 2,  /* round(keep_fraction * coefficients) largest */
    WT_KEEP_THRESHOLD = 3  /* magnitude > threshold */
} wt_compress_mode;

typedef struct wt_compress_params {
    wt_compress_mode mode;
    size_t keep_count;
    double keep_fraction;  /* in [0, 1] */
    double threshold;      /* >= 0 */
    uint64_t reserved[4];   /* zero; room to grow (docs/abi.md, "Growing a struct") */
} wt_compress_params;

WT_API void wt_compress_params_defaults(wt_compress_params *params); /* NULL: no-op */

typedef struct wt_compress_report {
    size_t coefficients;   /* positions in the full decomposition */
    size_t kept;
    size_t bytes;
    int levels;
    /* kept positions per level (0..levels) and subband; s only at [levels][S] */
    size_t kept_per_band[WT_MAX_LEVELS + 1][4];
    uint64_t reserved[8];   /* zero; room to grow (docs/abi.md, "Growing a struct") */
} wt_compress_report;

/* Thread safety: needs tex to itself: no warp or other call on tex may be
 * running (it rebuilds the CRS matrices and frees the built pyramids). */
WT_API wt_status wt_texture_compress(wt_context *ctx, wt_texture *tex,
                                     const wt_compress_params *params,
                                     wt_compress_report *report);

/* Pixels from the stored (possibly compressed) coefficients: inverse DWT,
 * inverse projection, crop to width x height. out: width*height*channels. */
WT_API wt_status wt_texture_reconstruct(const wt_texture *tex, float *out);

/* PSNR in dB of `approx` against `reference` (n floats) for peak value
 * `peak`; +inf when identical. */
WT_API wt_status wt_psnr(const float *reference, const float *approx, size_t n,
                         double peak, double *psnr_db);


/* ==== Resampling (paper sections 5 and 6) ================================
 * Conventions (docs/resampling.md):
 *   - texture coordinates (u, v): texel (i, j) covers [i, i+1) x [j, j+1),
 *     its sample at the centre (i + 1/2, j + 1/2);
 *   - output pixel (x, y) is evaluated at its centre x0 = (x + 1/2, y + 1/2);
 *   - the mapping tau goes from texture to output coordinates;
 *   - output = ( integral of F(u) T(u) du over the visible plane
 *                + background * (weight of h beyond the horizon) ) / integral of h,
 *     with F(u) = |det D tau(u)| h(tau(u) - x0), the exact warped prefilter. */

/* ---- Mapping tau: texture (u, v) -> output (x, y). */
typedef struct wt_mapping {
    /* Homography (row-major 3x3, used when `forward` is NULL):
     * (X, Y, W) = H (u, v, 1), output point (X / W, Y / W); the visible
     * plane is where W > 0 (wt_mapping_perspective chooses the sign so). */
    double h[9];
    /* Filled by wt_mapping_homography / wt_mapping_perspective (and
     * recomputed from h by wt_warp): H^-1 and det H. */
    double hinv[9];
    double det;
    /* User warp: all three callbacks, or none. Each returns 1 on success and
     * 0 where the point has no image (behind the camera / beyond the horizon). */
    int (*forward)(void *user, double u, double v, double *x, double *y);
    /* |det D tau(u, v)| */
    int (*jacobian_det)(void *user, double u, double v, double *det);
    int (*inverse)(void *user, double x, double y, double *u, double *v);
    void *user;
} wt_mapping;

/* A homography mapping, taken as given (the visible plane is W > 0); refused
 * when an entry is not finite or H is singular (|det H| <= 1e-12 |H|^3). */
WT_API wt_status wt_mapping_homography(wt_context *ctx, const double h[9], wt_mapping *out);
/* The homography taking texture point (src[2i], src[2i+1]) to output point
 * (dst[2i], dst[2i+1]), i = 0..3, as ImageMagick's -distort Perspective; its
 * sign is chosen so that W > 0 at the four source points. Degenerate point
 * sets (three collinear) are refused. */
WT_API wt_status wt_mapping_perspective(wt_context *ctx, const double src[8], const double dst[8],
                                        wt_mapping *out);
/* User callbacks (all three required).
 * Ownership: stores the pointers only; *user must stay valid while a warp
 * uses the mapping, and the callbacks may run on several threads at once
 * (see Threads and ownership). */
WT_API wt_status wt_mapping_callbacks(wt_context *ctx,
                                      int (*forward)(void *, double, double, double *, double *),
                                      int (*jacobian_det)(void *, double, double, double *),
                                      int (*inverse)(void *, double, double, double *, double *),
                                      void *user, wt_mapping *out);

/* ---- Screen-space prefilter h, in output pixels. */
typedef enum wt_filter_kind {
    WT_FILTER_GAUSSIAN = 0,       /* exp(-r^2 / (2 sigma^2)), r < radius   */
    WT_FILTER_BOX = 1,            /* separable: |dx|, |dy| < radius        */
    WT_FILTER_TENT = 2,           /* separable: (1 - |dx|/R)(1 - |dy|/R)   */
    WT_FILTER_RAISED_COSINE = 3,  /* radial: (1 + cos(pi r / R)) / 2       */
    WT_FILTER_MITCHELL = 4,       /* radial Mitchell-Netravali B = C = 1/3, r scaled by 2/R */
    WT_FILTER_LANCZOS3 = 5,       /* radial sinc(r') sinc(r'/3), r' = 3 r / R */
    WT_FILTER_DISC = 6,           /* radial: 1 for r < radius              */
    WT_FILTER_USER = 7            /* radial user function h(r), r < radius */
} wt_filter_kind;

typedef struct wt_prefilter {
    wt_filter_kind kind;
    double sigma;     /* gaussian only (default 0.5) */
    double radius;    /* support radius (defaults: gaussian 2, box 0.5, tent 1,
                         raised cosine 1, mitchell 2, lanczos3 3, disc 0.5) */
    double (*eval)(void *user, double r);   /* WT_FILTER_USER; wt_warp may call
                                               it on several threads at once;
                                               wt_warp refuses a function whose
                                               integral over the support (the
                                               48 x 48 quadrature) is not finite
                                               (WT_ERR_NON_FINITE) or not > 0
                                               (WT_ERR_INVALID_ARGUMENT) */
    void *user;
    uint64_t reserved[3];   /* zero; room to grow (docs/abi.md, "Growing a struct") */
} wt_prefilter;

/* Defaults for a kind; NULL: no-op. */
WT_API void wt_prefilter_defaults(wt_prefilter *filter, wt_filter_kind kind);
/* "gaussian", "box", "tent", "raised-cosine", "mitchell", "lanczos3", "disc". */
WT_API wt_status wt_prefilter_by_name(const char *name, wt_prefilter *filter);
WT_API const char *wt_prefilter_name(wt_filter_kind kind);
/* h at offset (dx, dy) from the pixel centre, unnormalised; 0 for a NULL
 * filter (and for a user filter without eval). */
WT_API double wt_prefilter_eval(const wt_prefilter *filter, double dx, double dy);

/* ---- Methods and parameters. */
typedef enum wt_method {
    WT_METHOD_WAVELET = 0,      /* the paper's method: raised-cosine patches, orthonormal D6 */
    WT_METHOD_DIRECT = 1,       /* ground truth: texel-centre sum, sum_n T(n) F(n + 1/2) */
    WT_METHOD_DIRECT_D6 = 2,    /* ground truth: integral of F against the D6
                                   reconstruction sum_k T0[k] Phi_{0,k}(u - 1/2) */
    WT_METHOD_INTERP = 3,       /* the default: F sampled on the lattice of a level
                                   (plus kept details of the interpolating transform),
                                   merged with the texture's pyramid in the basis of
                                   D6's autocorrelation (docs/resampling.md) */
    /* Baselines, what a user would otherwise reach for (docs/resampling.md,
     * "Baselines"; texel model, C path): */
    WT_METHOD_BILINEAR = 4,     /* the bilinear interpolant at the centre's preimage,
                                   no prefilter (the aliasing baseline) */
    WT_METHOD_TRILINEAR = 5,    /* a box-filtered MIP pyramid, level from the
                                   footprint's larger axis, as GPUs do */
    WT_METHOD_EWA = 6           /* elliptical weighted average on the MIP pyramid
                                   with an anisotropy clamp (max_aniso), after
                                   pbrt-v4's MIPMap::EWA */
} wt_method;

/* "wavelet", "direct", "direct-d6", "interp", "bilinear", "trilinear", "ewa";
 * "unknown" for other values. */
WT_API const char *wt_method_name(wt_method method);

/* The interp method with the OpenCL backend (wt_warp_params.interp_device):
 * SAMPLE: the device computes every pixel it can whole (level rule, samples
 * of F, sum against the pyramid) and the host threads do the rest in full:
 * pixels with sky or far parts in their support, the pixels the C path
 * refines with details, user mappings and filters; MERGE: the host threads
 * build each pixel's representation, details included, and the device
 * merges it with the pyramid. Either way the CPU path's image, to rounding
 * (docs/resampling.md). */
typedef enum wt_interp_device {
    WT_INTERP_DEVICE_SAMPLE = 0,
    WT_INTERP_DEVICE_MERGE = 1
} wt_interp_device;

typedef struct wt_warp_params {
    wt_method method;        /* default WT_METHOD_INTERP */
    float background[4];     /* beyond the horizon (default 0) */
    float border[4];         /* WT_WRAP_BORDER colour (default 0) */
    double tol;              /* the quality knob (default 1e-3); sets refine_tol,
                                patch_levels, filter_threshold (wavelet) and
                                interp_alpha, detail_tol (interp) */
    double refine_tol;       /* refinement: a cell is refined while its largest
                                |F - approximation| times its area exceeds this
                                times the integral of F (default tol) */
    int patch_levels;        /* truncation of rho's representation: 2 for tol >
                                3e-3, 3 (the paper's) down to 3e-4, else 4 */
    double filter_threshold; /* drop filter coefficients below this * max (default tol/10) */
    int max_depth;           /* wavelet: quadtree depth bound; interp: levels of
                                details below the sampled level (default 8) */
    /* interp method */
    wt_texel_model model;    /* texel-centre (default, as `direct`) or D6 (as
                                `direct-d6`: periodic and mirror wraps) */
    double interp_alpha;     /* level rule: the sampled level j is the largest with
                                2^j <= alpha * sigma_eff * s_min (s_min: texels per
                                pixel along the footprint's short axis; per axis
                                with aniso_levels, docs/resampling.md); default
                                min(2.2, (tol / 1e-3)^(1/6)), 1 at the default tol;
                                the warp uses at most 1.5 with a signed
                                prefilter (lanczos3, mitchell, user) */
    int aniso_levels;        /* the lattice step may differ between u and v by up
                                to 2^aniso_levels, so that a footprint stretched
                                along an axis samples at its own scale along each
                                (default 6; 0: one step for both, set by the short
                                axis; 0..16) */
    int interp_shear;        /* the largest integer shear of the texture that a
                                pixel whose footprint lies along a diagonal may
                                sample in (0..16, default 16; 0: none; texel
                                model, periodic and mirror wraps, homographies;
                                docs/resampling.md) */
    double detail_tol;       /* a detail d of level j is kept (and refined) where
                                |d| 4^j exceeds this times the pixel's weight
                                (default tol / 10; the warp uses at most 1e-3
                                with a signed prefilter) */
    float *error_map;        /* optional, out_w * out_h floats: the interp method's
                                per-pixel error estimate (0 for other methods);
                                written by the workers during the call only */
    wt_interp_device interp_device; /* interp with WT_BACKEND_OPENCL: what the device
                                does (default SAMPLE; see wt_interp_device); with
                                SAMPLE the device's pixels count 0 in error_map
                                and the error statistics (they have no details) */
    double max_aniso;        /* ewa: the ellipse's major axis is at most this times
                                its minor (the minor lengthened), 1..1024 (default 8) */
    double horizon_periods;  /* horizon rule: an output pixel covering more than
                                this many texture periods (or texture areas) is
                                averaged (default 4) */
    void (*progress)(void *user, double fraction);   /* optional, per tile, from the
                                                         calling thread, no worker
                                                         running (see Threads and
                                                         ownership) */
    void *progress_user;
    /* Execution; none of these changes the output (bit for bit, except the
     * backend: see merge_precision). */
    wt_backend backend;      /* interp and wavelet methods: WT_BACKEND_CPU
                                (default) or WT_BACKEND_OPENCL (needs a ctx;
                                interp: see interp_device; wavelet: the filters
                                are built on the host while the device merges
                                the previous tile) */
    int threads;             /* host worker threads: 0 (default) = every online
                                core, else 1..256; started and joined within
                                the call, the calling thread one of them */
    size_t tile_pixels;      /* output pixels per tile: 0 (default) = 1024 */
    wt_precision merge_precision; /* OpenCL merge accumulation: double (default)
                                where the device has fp64, else float with
                                compensated (Kahan) summation; FLOAT forces the
                                latter. The CPU merge always uses double. */
    uint64_t reserved[10];   /* zero; room to grow (docs/abi.md, "Growing a struct") */
} wt_warp_params;

/* Defaults for tol = 1e-3; NULL: no-op (so for wt_warp_params_set_tol). */
WT_API void wt_warp_params_defaults(wt_warp_params *params);
/* Sets tol and the settings it controls (refine_tol, filter_threshold,
 * patch_levels, interp_alpha, detail_tol); set any of them afterwards to
 * override it. */
WT_API void wt_warp_params_set_tol(wt_warp_params *params, double tol);

typedef struct wt_warp_stats {
    size_t pixels;
    double patches_mean, patches_max;            /* wavelet: quadtree patches */
    double filter_coefs_mean, filter_coefs_max;  /* wavelet: filter coefficients */
    double merge_pairs_mean, merge_pairs_max;    /* wavelet: both non-zero */
    double texels_mean, texels_max;              /* direct: texels summed; bilinear,
                                                    trilinear, ewa: texels read */
    double samples_mean, samples_max;            /* interp: filter evaluations */
    double level_mean, level_max;                /* interp: sampled level */
    double error_mean, error_max;                /* interp: error estimate, in the
                                                    texture's units (docs/resampling.md) */
    size_t sheared_pixels;                       /* interp: pixels sampled in a
                                                    sheared texture */
    int shears;                                  /* interp: distinct shears used */
    int pyramid_levels;                          /* interp: pyramid levels built */
    size_t pyramid_bytes;                        /* interp: their memory */
    double build_seconds;     /* filter build (and direct sums), summed over threads */
    double merge_seconds;     /* CPU: summed over threads; OpenCL: kernel time */
    double transfer_seconds;  /* OpenCL: host <-> device copies (0 on the CPU) */
    double pack_seconds;      /* OpenCL: packing the filters of each tile */
    double total_seconds;     /* wall clock of the call */
    int threads;              /* host worker threads used */
    wt_backend backend;       /* where the merge ran */
    wt_precision merge_precision; /* accumulation of the merge that ran */
    uint64_t reserved[15];   /* zero; room to grow (docs/abi.md, "Growing a struct") */
} wt_warp_stats;

/* Resamples `tex` through `map` with prefilter `filter` into an out_w x out_h
 * image of tex's channel count (interleaved floats in `out`). `params` may be
 * NULL (the defaults); `stats` may be NULL. On failure the contents of `out`
 * are unspecified.
 * Thread safety: warps on one texture may run at once, each with its own
 * ctx or NULL (Threads and ownership); the OpenCL backend
 * needs a ctx, which it uses from the calling thread only.
 * Ownership: keeps nothing of its arguments after it returns; what it
 * built for tex (decomposition, pyramids) stays on tex. */
WT_API wt_status wt_warp(wt_context *ctx, const wt_texture *tex, const wt_mapping *map,
                         const wt_prefilter *filter, size_t out_w, size_t out_h,
                         const wt_warp_params *params, float *out, wt_warp_stats *stats);

#ifdef __cplusplus
}
#endif

#endif /* WAVETEX_H */
