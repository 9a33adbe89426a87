/* An output file that is complete or absent (cli/out_file.c): the image is
 * written to a hidden temporary beside OUT, every write, the flush to the
 * disk and the close checked, and only then renamed over OUT. On any
 * failure, on SIGINT, SIGTERM, SIGHUP or SIGPIPE while it is written, and at
 * an exit() from inside a codec, the temporary is removed; OUT is left as it
 * was. Only one temporary is open at a time (the CLI writes its files one
 * after the other). The int functions but wtof_temp_name return 0 or an
 * errno value. */
#ifndef WAVETEX_CLI_OUT_FILE_H
#define WAVETEX_CLI_OUT_FILE_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* dir + ".wavetex-PID" + OUT's extension: the same directory (so the
 * rename is atomic) and extension (so a writer knows the format), short
 * whatever OUT's name. 0 when it does not fit in cap. */
int wtof_temp_name(const char *target, char *tmp, size_t cap);

/* Names target's temporary into tmp (as wtof_temp_name) and arms its
 * removal at a fatal signal or exit; 0, or ENAMETOOLONG. */
int wtof_begin(const char *target, char *tmp, size_t cap);
/* Creates tmp (replacing a stale one: PIDs are reused) and writes n bytes
 * into it, flushes them to the disk (fsync, on the same descriptor, which
 * is the one a write-back error is reported to) and closes it; 0 or the
 * errno of the first failure (ENOSPC, EFBIG, EIO). */
int wtof_write(const char *tmp, const void *bytes, size_t n);
/* Flushes tmp, however written, to the disk (fsync); 0 or errno. */
int wtof_sync(const char *tmp);
/* Renames tmp over target and disarms; 0 or errno (tmp then still armed). */
int wtof_commit(const char *tmp, const char *target);
/* Removes tmp and disarms. */
void wtof_abandon(const char *tmp);

/* Once, at start: SIGXFSZ ignored, so that a file past `ulimit -f` fails
 * its write with EFBIG instead of killing the process with the temporary
 * left behind. */
void wtof_ignore_file_size_signal(void);

#ifdef __cplusplus
}
#endif

#endif
