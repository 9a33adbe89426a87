/* An LD_PRELOAD shim for the catalogue's write cases (tests/extremes/run.sh):
 * it acts only on files whose name begins ".wavetex-" (the CLI's
 * temporaries, cli/out_file.c) and leaves every other write alone.
 *
 *   WT_WRITE_ENOSPC_AFTER=N  a full file system: once N bytes have gone
 *       into such files, writes fail with ENOSPC (the one that crosses N
 *       writes what fits, as the kernel does), and statvfs() then reports
 *       no free blocks, as on a disk that is full.
 *   WT_WRITE_STOP=FILE  the first write into such a file creates FILE and
 *       then waits for a signal, so that a test can send one while the
 *       write is under way, without racing it.
 *
 * write, pwrite, writev and fwrite are wrapped: the CLI's own writes use
 * write(), libtiff write(), the other OpenImageIO writers fwrite(). With
 * WT_WRITE_STOP, SIGINT is given back its default action at start: a shell
 * starts its background jobs with SIGINT ignored, and the test stands for
 * the user's ^C. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/statvfs.h>
#include <sys/uio.h>
#include <unistd.h>

static long long budget = -1;   /* bytes left before ENOSPC; -1: no limit */
static const char *stop_file;
static int ready;

__attribute__((constructor)) static void shim_init(void)
{
    const char *n = getenv("WT_WRITE_ENOSPC_AFTER");
    budget = n ? atoll(n) : -1;
    stop_file = getenv("WT_WRITE_STOP");
    if (stop_file)
        signal(SIGINT, SIG_DFL);
    ready = 1;
}

/* Whether fd is one of the CLI's temporaries. */
static int is_temporary(int fd)
{
    char link[64], path[PATH_MAX];
    ssize_t n;
    const char *base;
    if (!ready || fd < 0)
        return 0;
    snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
    n = readlink(link, path, sizeof path - 1);
    if (n <= 0)
        return 0;
    path[n] = '\0';
    base = strrchr(path, '/');
    return strncmp(base ? base + 1 : path, ".wavetex-", 9) == 0;
}

static void stop_here(void)
{
    int fd = open(stop_file, O_WRONLY | O_CREAT, 0644);
    if (fd >= 0)
        close(fd);
    for (;;)
        pause();
}

/* How many of n bytes may go to fd: n, fewer at the budget's end, or -1
 * with errno ENOSPC once it is spent. */
static ssize_t allowed(int fd, size_t n)
{
    if (!is_temporary(fd))
        return (ssize_t)n;
    if (stop_file)
        stop_here();
    if (budget < 0)
        return (ssize_t)n;
    if (budget == 0) {
        errno = ENOSPC;
        return -1;
    }
    if ((long long)n > budget)
        n = (size_t)budget;
    budget -= (long long)n;
    return (ssize_t)n;
}

/* libc's own function, looked up at the first call. */
#define REAL(name)                                                                             \
    static name##_fn real_##name;                                                              \
    if (!real_##name)                                                                          \
    *(void **)&real_##name = dlsym(RTLD_NEXT, #name)
typedef ssize_t (*write_fn)(int, const void *, size_t);
typedef ssize_t (*pwrite_fn)(int, const void *, size_t, off_t);
typedef ssize_t (*writev_fn)(int, const struct iovec *, int);
typedef size_t (*fwrite_fn)(const void *, size_t, size_t, FILE *);
typedef int (*statvfs_fn)(const char *, struct statvfs *);

ssize_t write(int fd, const void *buf, size_t n)
{
    REAL(write);
    const ssize_t k = allowed(fd, n);
    return k < 0 ? -1 : real_write(fd, buf, (size_t)k);
}

ssize_t pwrite(int fd, const void *buf, size_t n, off_t at)
{
    REAL(pwrite);
    const ssize_t k = allowed(fd, n);
    return k < 0 ? -1 : real_pwrite(fd, buf, (size_t)k, at);
}

ssize_t pwrite64(int fd, const void *buf, size_t n, off64_t at)
{
    return pwrite(fd, buf, n, at);
}

ssize_t writev(int fd, const struct iovec *iov, int cnt)
{
    REAL(writev);
    size_t total = 0;
    int i;
    for (i = 0; i < cnt; ++i)
        total += iov[i].iov_len;
    if (allowed(fd, total) != (ssize_t)total) {
        errno = ENOSPC;   /* all or nothing: simpler than splitting iov */
        return -1;
    }
    return real_writev(fd, iov, cnt);
}

size_t fwrite(const void *buf, size_t size, size_t count, FILE *f)
{
    REAL(fwrite);
    ssize_t k;
    size_t got;
    if (size == 0 || count == 0 || count > (size_t)-1 / size)
        return real_fwrite(buf, size, count, f);
    k = allowed(fileno(f), size * count);
    if (k < 0)
        return 0;
    got = real_fwrite(buf, size, (size_t)k / size, f);
    if ((size_t)k < size * count)
        errno = ENOSPC;
    return got;
}

/* A spent budget is a full disk: no blocks left to anyone. */
int statvfs(const char *path, struct statvfs *st)
{
    REAL(statvfs);
    const int rc = real_statvfs(path, st);
    if (rc == 0 && budget == 0)
        st->f_bfree = st->f_bavail = 0;
    return rc;
}
