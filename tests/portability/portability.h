/* Shared pieces of the portability program (tests/portability/): what one
 * device run needs, and the tallies behind its summary lines. */
#ifndef WT_PORTABILITY_H
#define WT_PORTABILITY_H

#include "wavetex.h"

#include <stddef.h>

#ifdef __GNUC__
#define PORT_PRINTF(f, a) __attribute__((format(printf, f, a)))
#else
#define PORT_PRINTF(f, a)
#endif

typedef struct port_wg {
    size_t x, y;   /* 0 x 0: the runtime's choice */
} port_wg;

/* One device and the run's settings. */
typedef struct port_device {
    int index;                  /* into wt_opencl_devices, as WAVETEX_DEVICE takes it */
    const wt_device_info *info;
    int small;                  /* WAVETEX_TEST_SMALL: Oclgrind-sized inputs */
    int fresh_contexts;         /* WAVETEX_TEST_OCLGRIND: a cl_context per device call */
    const port_wg *wgs;         /* work-group sizes to run */
    size_t nwgs;
} port_device;

/* One summary line: (device, kernel, precision) and the cases behind it. */
typedef struct port_tally {
    char what[112];             /* "device [0] lifting forward float" */
    int cases, failures, shown;
    double max_err;
} port_tally;

void port_tally_init(port_tally *t, const char *fmt, ...) PORT_PRINTF(2, 3);
/* Records one case with error measure `err`; when !ok prints `fmt` as the
 * failure's detail (the first few per tally). */
void port_case(port_tally *t, int ok, double err, const char *fmt, ...) PORT_PRINTF(4, 5);
/* Prints the summary line ("N cases, max ERR_NAME E (tol TOL)EXTRA, PASS";
 * err_name NULL leaves out the error) and adds the tally to the run's
 * totals. */
void port_summary(const port_tally *t, const char *err_name, double tol, const char *extra);
/* Prints "WHAT: skipped (REASON)"; no cases. */
void port_skipped(const port_tally *t, const char *reason);

/* A fresh context on device d with work-group size wg, opened; NULL after
 * recording the failure as a case of t. */
wt_context *port_open(const port_device *d, const port_wg *wg, port_tally *t);

const char *port_precision_name(wt_precision p);

/* The kernels (port_lifting.c, port_merge.c, port_interp.c). */
void port_lifting(const port_device *d);

typedef struct port_merge_fixture port_merge_fixture;
/* Textures and tiles of random filters with their C references, checked
 * against each other (one host summary line); NULL on failure (reported). */
port_merge_fixture *port_merge_fixtures(int small, int *count);
void port_merge_fixtures_free(port_merge_fixture *fx, int count);
void port_merge(const port_device *d, const port_merge_fixture *fx, int count);

/* The interp method's kernels (port_interp.c): random scenes with their C
 * references (one host summary line); NULL on failure (reported). */
typedef struct port_interp_fixture port_interp_fixture;
port_interp_fixture *port_interp_fixtures(int small, int *count);
void port_interp_fixtures_free(port_interp_fixture *fx, int count);
void port_interp(const port_device *d, const port_interp_fixture *fx, int count);

#endif
