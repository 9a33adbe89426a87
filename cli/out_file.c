/* Complete-or-absent output files (cli/out_file.h). The temporary's name
 * is kept in a static buffer so that the signal handler, which may only
 * make async-signal-safe calls, can unlink it: the handler removes it,
 * then re-raises the signal with the default action, so that the exit
 * status is still 128 + the signal's number. */
#define _POSIX_C_SOURCE 200809L
#include "out_file.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static char armed_path[PATH_MAX + 64];
static volatile sig_atomic_t armed;

static void remove_armed(void)
{
    if (armed)
        unlink(armed_path);
}

static void on_fatal_signal(int sig)
{
    /* SA_RESETHAND put back the default action and SA_NODEFER lets this
     * raise() take effect at once. */
    remove_armed();
    raise(sig);
}

/* Once: the handlers (where the signal is not ignored: a `nohup` run keeps
 * ignoring SIGHUP) and the exit hook (a codec that calls exit(), as
 * libjpeg's default error handler does, leaves nothing). */
static void install_once(void)
{
    static int done;
    static const int sigs[] = { SIGINT, SIGTERM, SIGHUP, SIGPIPE };
    size_t i;
    if (done)
        return;
    done = 1;
    for (i = 0; i < sizeof sigs / sizeof sigs[0]; ++i) {
        struct sigaction sa, old;
        if (sigaction(sigs[i], NULL, &old) != 0 || old.sa_handler == SIG_IGN)
            continue;
        memset(&sa, 0, sizeof sa);
        sa.sa_handler = on_fatal_signal;
        sa.sa_flags = (int)(SA_RESETHAND | SA_NODEFER);
        sigemptyset(&sa.sa_mask);
        sigaction(sigs[i], &sa, NULL);
    }
    atexit(remove_armed);
}

void wtof_ignore_file_size_signal(void)
{
    signal(SIGXFSZ, SIG_IGN);
}

static const char *extension_of(const char *path)
{
    const char *slash = strrchr(path, '/');
    const char *name = slash ? slash + 1 : path;
    const char *dot = strrchr(name, '.');
    return !dot || dot == name ? "" : dot;
}

int wtof_temp_name(const char *target, char *tmp, size_t cap)
{
    const char *slash = strrchr(target, '/');
    const int dirlen = slash ? (int)(slash - target + 1) : 0;
    const int n = snprintf(tmp, cap, "%.*s.wavetex-%ld%s", dirlen, target, (long)getpid(),
                           extension_of(target));
    return n >= 0 && (size_t)n < cap;
}

int wtof_begin(const char *target, char *tmp, size_t cap)
{
    install_once();
    if (!wtof_temp_name(target, tmp, cap) || strlen(tmp) >= sizeof armed_path)
        return ENAMETOOLONG;
    armed = 0;
    memcpy(armed_path, tmp, strlen(tmp) + 1);
    armed = 1;
    return 0;
}

int wtof_write(const char *tmp, const void *bytes, size_t n)
{
    const char *p = bytes;
    int fd, e = 0;
    do
        fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC, 0666);
    while (fd < 0 && errno == EINTR);
    if (fd < 0)
        return errno;
    while (n > 0 && e == 0) {
        const ssize_t got = write(fd, p, n);
        if (got > 0) {
            p += got;
            n -= (size_t)got;
        } else if (got < 0 && errno != EINTR) {
            e = errno;
        } else if (got == 0) {
            e = EIO;   /* no progress and no error: never the case for a file */
        }
    }
    /* fsync on this descriptor: a write-back error is reported to the
     * descriptors open when it happened, not to one opened afterwards. */
    if (e == 0 && fsync(fd) != 0 && errno != EINVAL)   /* EINVAL: no fsync there */
        e = errno;
    if (close(fd) != 0 && e == 0 && errno != EINTR)
        e = errno;
    return e;
}

int wtof_sync(const char *tmp)
{
    int fd, e = 0;
    do
        fd = open(tmp, O_RDONLY);
    while (fd < 0 && errno == EINTR);
    if (fd < 0)
        return errno;
    if (fsync(fd) != 0 && errno != EINVAL)   /* EINVAL: a file system without fsync */
        e = errno;
    if (close(fd) != 0 && e == 0 && errno != EINTR)
        e = errno;
    return e;
}

int wtof_commit(const char *tmp, const char *target)
{
    if (rename(tmp, target) != 0)
        return errno;
    armed = 0;
    return 0;
}

void wtof_abandon(const char *tmp)
{
    unlink(tmp);
    armed = 0;
}
