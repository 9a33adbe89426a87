/* Host worker threads (lib/common/parallel.h): the count a call uses and a
 * loop over items that the threads take one at a time. */
#include "common/parallel.h"

#include <pthread.h>
#include <stdlib.h>
#include <unistd.h>

int wt_warp_thread_count(int requested)
{
    long n;
    if (requested > 0)
        return requested;
    n = sysconf(_SC_NPROCESSORS_ONLN);
    if (n < 1)
        n = 1;
    return n > WT_WARP_MAX_THREADS ? WT_WARP_MAX_THREADS : (int)n;
}

/* wt_parallel_for's shared state: the next item, under the lock. */
typedef struct parallel_job {
    void (*fn)(void *arg, int worker, size_t i);
    void *arg;
    size_t count, next;
    pthread_mutex_t lock;
} parallel_job;

typedef struct parallel_worker {
    parallel_job *job;
    int id;
} parallel_worker;

static void *parallel_run(void *arg)
{
    parallel_worker *w = arg;
    parallel_job *job = w->job;
    for (;;) {
        size_t i;
        pthread_mutex_lock(&job->lock);
        i = job->next < job->count ? job->next++ : job->count;
        pthread_mutex_unlock(&job->lock);
        if (i >= job->count)
            return NULL;
        job->fn(job->arg, w->id, i);
    }
}

wt_status wt_parallel_for(int nworkers, size_t count, void (*fn)(void *arg, int worker, size_t i),
                          void *arg)
{
    pthread_t threads[WT_WARP_MAX_THREADS];
    parallel_worker workers[WT_WARP_MAX_THREADS];
    int started[WT_WARP_MAX_THREADS];
    parallel_job job;
    int i;
    size_t k;
    if (nworkers < 1)
        nworkers = 1;
    if (nworkers > WT_WARP_MAX_THREADS)
        nworkers = WT_WARP_MAX_THREADS;
    if (nworkers == 1 || count < 2) {
        for (k = 0; k < count; k++)
            fn(arg, 0, k);
        return WT_OK;
    }
    job.fn = fn;
    job.arg = arg;
    job.count = count;
    job.next = 0;
    if (pthread_mutex_init(&job.lock, NULL) != 0)
        return WT_ERR_OUT_OF_MEMORY;
    for (i = 0; i < nworkers; i++) {
        workers[i].job = &job;
        workers[i].id = i;
    }
    for (i = 1; i < nworkers; i++)
        started[i] = pthread_create(&threads[i], NULL, parallel_run, &workers[i]) == 0;
    parallel_run(&workers[0]);
    for (i = 1; i < nworkers; i++)
        if (started[i])
            pthread_join(threads[i], NULL);
    /* a worker whose thread did not start took no item: the others took them all */
    pthread_mutex_destroy(&job.lock);
    return WT_OK;
}
