/* An LD_PRELOAD shim for the CLI's allocation-failure sweep
 * (tests/alloc/cli_sweep.sh): malloc, calloc and realloc count their calls
 * and the Nth fails (returns NULL, errno ENOMEM) when WT_ALLOC_FAIL=N; with
 * WT_ALLOC_COUNT=FILE the count is written there at exit. Every other call
 * goes to glibc's own allocator (__libc_malloc and friends, so no dlsym,
 * which itself allocates). Counting is off until the first call reads the
 * environment, and the count covers the whole process: libc's own
 * allocations (stdio buffers, fopen) fail in turn too. */
#define _GNU_SOURCE
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>

void *__libc_malloc(size_t n);
void *__libc_calloc(size_t n, size_t s);
void *__libc_realloc(void *p, size_t n);

static long fail_at = -2;   /* -2: not read yet; 0: never */
static long counted = 0;
static const char *count_file = NULL;

static int fail_now(void)
{
    if (fail_at == -2) {
        const char *s;
        fail_at = -1;   /* reading the environment allocates nothing */
        s = getenv("WT_ALLOC_FAIL");
        count_file = getenv("WT_ALLOC_COUNT");
        fail_at = s ? atol(s) : 0;
    }
    if (fail_at < 0)
        return 0;
    if (++counted == fail_at) {
        errno = ENOMEM;
        return 1;
    }
    return 0;
}

void *malloc(size_t n)
{
    return fail_now() ? NULL : __libc_malloc(n);
}

void *calloc(size_t n, size_t s)
{
    return fail_now() ? NULL : __libc_calloc(n, s);
}

void *realloc(void *p, size_t n)
{
    return fail_now() ? NULL : __libc_realloc(p, n);
}

__attribute__((destructor)) static void write_count(void)
{
    FILE *f;
    long n = counted;
    if (!count_file)
        return;
    fail_at = -1;   /* fopen allocates: stop counting */
    f = fopen(count_file, "w");
    if (f) {
        fprintf(f, "%ld\n", n);
        fclose(f);
    }
}
