/* Monotonic wall clock, for the timings in wt_warp_stats. */
#ifndef WT_CLOCK_H
#define WT_CLOCK_H

/* Seconds since an arbitrary start (CLOCK_MONOTONIC). */
double wt_seconds_now(void);

#endif
