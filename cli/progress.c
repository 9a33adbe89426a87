/* A one-line progress bar on stderr, drawn only when stderr is a terminal,
 * so pipes, logs and the golden tests never see it. After the count it shows
 * the elapsed time and, once some work is done, an estimate of the time left
 * (the elapsed time scaled by the work left: steps are taken as equal). */
#include "cli.h"

#include <string.h>
#include <unistd.h>

#define BAR_WIDTH 30

static int active = 0;
static int bar_total = 0;
static int drawn = 0; /* characters of the last line drawn, to erase it */
static double bar_start = 0.0;
static const char *bar_label = "";

/* "m:ss", or "h:mm:ss" from an hour on. */
static void format_time(char *buf, size_t cap, double ms)
{
    long s = ms > 0 ? (long)(ms / 1e3 + 0.5) : 0;
    if (s >= 3600)
        snprintf(buf, cap, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
    else
        snprintf(buf, cap, "%ld:%02ld", s / 60, s % 60);
}

void cli_progress_begin(const char *label, int total)
{
    active = isatty(STDERR_FILENO) && total > 0;
    bar_total = total;
    bar_label = label;
    bar_start = cli_now_ms();
    drawn = 0;
    cli_progress_step(0);
}

void cli_progress_step(int done)
{
    char line[256], elapsed[32], left[32];
    double ms;
    int filled, i, n;
    if (!active)
        return;
    if (done > bar_total)
        done = bar_total;
    filled = done * BAR_WIDTH / bar_total;
    ms = cli_now_ms() - bar_start;
    format_time(elapsed, sizeof elapsed, ms);
    if (done > 0)
        format_time(left, sizeof left, ms * (double)(bar_total - done) / (double)done);
    else
        snprintf(left, sizeof left, "-:--");
    n = snprintf(line, sizeof line, "\r%s [", bar_label);
    for (i = 0; i < BAR_WIDTH && n > 0 && (size_t)n < sizeof line - 1; ++i)
        line[n++] = i < filled ? '#' : '.';
    if (n > 0 && (size_t)n < sizeof line)
        snprintf(line + n, sizeof line - (size_t)n, "] %d/%d %s elapsed, ETA %s", done,
                 bar_total, elapsed, left);
    n = (int)strlen(line) - 1; /* less the \r */
    /* A shorter line than the last (the ETA's digits) leaves no trail. */
    fprintf(stderr, "%s%*s", line, drawn > n ? drawn - n : 0, "");
    if (drawn > n)
        fprintf(stderr, "\r%s", line + 1);
    drawn = n > drawn ? n : drawn;
    fflush(stderr);
}

void cli_progress_end(void)
{
    if (!active)
        return;
    /* Erase the bar so the terminal shows only the results. */
    fprintf(stderr, "\r%*s\r", drawn, "");
    fflush(stderr);
    active = 0;
}
