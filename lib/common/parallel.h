/* Host worker threads: how many a call uses, and a parallel loop. */
#ifndef WT_PARALLEL_H
#define WT_PARALLEL_H

#include "wavetex.h"

#include <stddef.h>

#define WT_WARP_MAX_THREADS 256

/* Worker threads for params.threads (0: every online core, at most
 * WT_WARP_MAX_THREADS). */
int wt_warp_thread_count(int requested);

/* fn(arg, worker, i) for every i in 0 .. count - 1, on nworkers threads (the
 * caller's among them), worker in 0 .. nworkers - 1; fn writes only its
 * item's or its worker's data. WT_ERR_OUT_OF_MEMORY when no lock could be
 * made (nothing ran). */
wt_status wt_parallel_for(int nworkers, size_t count, void (*fn)(void *arg, int worker, size_t i),
                          void *arg);

#endif
