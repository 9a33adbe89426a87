/* A one-line progress bar on stderr, drawn only when stderr is a terminal,
 * so pipes, logs and the golden tests never see it. */
#include "cli.h"

#include <unistd.h>

#define BAR_WIDTH 30

static int active = 0;
static int bar_total = 0;
static const char *bar_label = "";

void cli_progress_begin(const char *label, int total)
{
    active = isatty(STDERR_FILENO) && total > 0;
    bar_total = total;
    bar_label = label;
    cli_progress_step(0);
}

void cli_progress_step(int done)
{
    int filled, i;
    if (!active)
        return;
    if (done > bar_total)
        done = bar_total;
    filled = done * BAR_WIDTH / bar_total;
    fprintf(stderr, "\r%s [", bar_label);
    for (i = 0; i < BAR_WIDTH; ++i)
        fputc(i < filled ? '#' : '.', stderr);
    fprintf(stderr, "] %d/%d", done, bar_total);
    fflush(stderr);
}

void cli_progress_end(void)
{
    int i, n;
    if (!active)
        return;
    /* Erase the bar so the terminal shows only the results. */
    n = (int)sizeof "] 0/0" + BAR_WIDTH + 24;
    fputc('\r', stderr);
    for (i = 0; i < n; ++i)
        fputc(' ', stderr);
    fputc('\r', stderr);
    fflush(stderr);
    active = 0;
}
