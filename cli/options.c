/* Messages and strict option parsing for the wavetex CLI. */
#include "cli.h"

#include <ctype.h>
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static const char *current_command = NULL;

void cli_set_command(const char *name)
{
    current_command = name;
}

const char *cli_command(void)
{
    return current_command;
}

static void print_prefix(void)
{
    cli_progress_end(); /* a message never lands on the progress bar's line */
    if (current_command != NULL)
        fprintf(stderr, "wavetex: %s: ", current_command);
    else
        fprintf(stderr, "wavetex: ");
}

void cli_error(const char *fmt, ...)
{
    va_list ap;
    print_prefix();
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
}

int cli_usage_error(const char *fmt, ...)
{
    va_list ap;
    print_prefix();
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    if (current_command != NULL)
        fprintf(stderr, "Try 'wavetex %s --help' for more information.\n", current_command);
    else
        fprintf(stderr, "Try 'wavetex --help' for more information.\n");
    return CLI_EXIT_USAGE;
}

int cli_status_error(const wt_context *ctx, wt_status st, const char *fmt, ...)
{
    va_list ap;
    const char *detail = ctx != NULL ? wt_context_errmsg(ctx) : "";
    print_prefix();
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fprintf(stderr, ": %s (%s)", wt_status_string(st), wt_status_name(st));
    if (detail != NULL && detail[0] != '\0')
        fprintf(stderr, ": %s", detail);
    fputc('\n', stderr);
    return CLI_EXIT_FAILURE;
}

int cli_parse_long(const char *option, const char *text, long min, long max, long *out)
{
    char *end = NULL;
    long v;
    if (text[0] == '\0') {
        cli_usage_error("%s: empty value, expected an integer", option);
        return -1;
    }
    if (isspace((unsigned char)text[0])) {
        cli_usage_error("%s: invalid integer '%s'", option, text);
        return -1;
    }
    errno = 0;
    v = strtol(text, &end, 10);
    if (end == text || *end != '\0') {
        cli_usage_error("%s: invalid integer '%s'", option, text);
        return -1;
    }
    if (errno == ERANGE || v < min || v > max) {
        cli_usage_error("%s: %s is out of range (%ld to %ld)", option, text, min, max);
        return -1;
    }
    *out = v;
    return 0;
}

int cli_parse_double(const char *option, const char *text, double min, double max,
                     double *out)
{
    char *end = NULL;
    double v;
    if (text[0] == '\0') {
        cli_usage_error("%s: empty value, expected a number", option);
        return -1;
    }
    if (isspace((unsigned char)text[0])) {
        cli_usage_error("%s: invalid number '%s'", option, text);
        return -1;
    }
    errno = 0;
    v = strtod(text, &end);
    if (end == text || *end != '\0') {
        cli_usage_error("%s: invalid number '%s'", option, text);
        return -1;
    }
    /* Overflow (1e999) and "inf"/"nan" are errors; underflow to a tiny value is fine. */
    if (errno == ERANGE && fabs(v) > 1.0) {
        cli_usage_error("%s: %s is out of range (too large for a double)", option, text);
        return -1;
    }
    if (!isfinite(v)) {
        cli_usage_error("%s: %s is not a finite number", option, text);
        return -1;
    }
    if (v < min || v > max) {
        if (isinf(max))
            cli_usage_error("%s: %s is out of range (must be >= %g)", option, text, min);
        else
            cli_usage_error("%s: %s is out of range (%g to %g)", option, text, min, max);
        return -1;
    }
    *out = v;
    return 0;
}

int cli_parse_choice(const char *option, const char *text, const char *const *choices,
                     int *out)
{
    char list[256];
    size_t used = 0;
    int i;
    for (i = 0; choices[i] != NULL; ++i) {
        if (strcmp(text, choices[i]) == 0) {
            *out = i;
            return 0;
        }
    }
    list[0] = '\0';
    for (i = 0; choices[i] != NULL; ++i) {
        int n = snprintf(list + used, sizeof list - used, "%s%s", i ? ", " : "", choices[i]);
        if (n < 0 || (size_t)n >= sizeof list - used)
            break;
        used += (size_t)n;
    }
    cli_usage_error("%s: invalid value '%s' (expected one of: %s)", option, text, list);
    return -1;
}

int cli_getopt_error(int c, char **argv)
{
    const char *arg = argv[optind - 1];
    char name[128];
    size_t len;
    if (optopt != 0 && (arg == NULL || strncmp(arg, "--", 2) != 0)) {
        snprintf(name, sizeof name, "-%c", optopt);
    } else {
        /* A long option, possibly written --name=value: report --name. */
        len = strcspn(arg, "=");
        if (len >= sizeof name)
            len = sizeof name - 1;
        memcpy(name, arg, len);
        name[len] = '\0';
    }
    if (c == ':')
        return cli_usage_error("option '%s' requires an argument", name);
    if (optopt != 0 && strncmp(arg, "--", 2) == 0)
        return cli_usage_error("option '%s' does not take an argument", name);
    return cli_usage_error("unknown option '%s'", name);
}

double cli_now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}
