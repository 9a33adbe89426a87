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

/* A message on stderr, with every word (a run without spaces) longer than
 * LONG_WORD shortened to its start, a count and its end: a 100 KB argument
 * or name is named, not echoed whole. */
#define LONG_WORD 200
static void print_message(const char *fmt, va_list ap) CLI_PRINTF(1, 0);
static void print_message(const char *fmt, va_list ap)
{
    char small[1024], *msg = small;
    va_list copy;
    int n;
    size_t i = 0;
    va_copy(copy, ap);
    n = vsnprintf(small, sizeof small, fmt, copy);
    va_end(copy);
    if (n < 0)
        return;
    if ((size_t)n >= sizeof small) {
        msg = malloc((size_t)n + 1);
        if (msg == NULL) {   /* out of memory: the message cut at 1023 bytes */
            fputs(small, stderr);
            return;
        }
        vsnprintf(msg, (size_t)n + 1, fmt, ap);
    }
    while (msg[i] != '\0') {
        size_t w = strcspn(msg + i, " \n\t");
        if (w > LONG_WORD)
            fprintf(stderr, "%.120s[... %zu bytes ...]%.40s", msg + i, w - 160, msg + i + w - 40);
        else
            fwrite(msg + i, 1, w, stderr);
        i += w;
        if (msg[i] != '\0')
            fputc(msg[i++], stderr);
    }
    if (msg != small)
        free(msg);
}

void cli_error(const char *fmt, ...)
{
    va_list ap;
    print_prefix();
    va_start(ap, fmt);
    print_message(fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
}

int cli_usage_error(const char *fmt, ...)
{
    va_list ap;
    print_prefix();
    va_start(ap, fmt);
    print_message(fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    if (current_command != NULL)
        fprintf(stderr, "Try 'wavetex %s --help' for more information.\n", current_command);
    else
        fprintf(stderr, "Try 'wavetex --help' for more information.\n");
    return CLI_EXIT_USAGE;
}

int cli_status_verror(const wt_context *ctx, wt_status st, const char *fmt, va_list ap)
{
    print_prefix();
    print_message(fmt, ap);
    fprintf(stderr, ": ");
    cli_print_status(ctx, st);
    fputc('\n', stderr);
    return CLI_EXIT_FAILURE;
}

void cli_print_status(const wt_context *ctx, wt_status st)
{
    const char *detail = ctx != NULL ? wt_context_errmsg(ctx) : "";
    size_t len = detail != NULL ? strlen(detail) : 0;
    /* A build log ends in a newline; the caller ends the line. */
    while (len > 0 && isspace((unsigned char)detail[len - 1]))
        --len;
    fprintf(stderr, "%s (%s)", wt_status_string(st), wt_status_name(st));
    if (len > 0)
        fprintf(stderr, ": %.*s", (int)len, detail);
}

int cli_status_error(const wt_context *ctx, wt_status st, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    cli_status_verror(ctx, st, fmt, ap);
    va_end(ap);
    return CLI_EXIT_FAILURE;
}

/* strtol and strtod take what the docs call no number: a '+' sign, and
 * strtod hexadecimal ("0x1", "0x1p-3"). Numbers are decimal, signed by
 * '-' only (docs/cli.md). */
static int non_decimal(const char *text)
{
    if (text[0] == '+')
        return 1;
    if (text[0] == '-')
        ++text;
    return text[0] == '0' && (text[1] == 'x' || text[1] == 'X');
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
    if (non_decimal(text)) {
        cli_usage_error("%s: invalid integer '%s' (decimal digits, signed by '-' only)",
                        option, text);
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
    if (non_decimal(text)) {
        cli_usage_error("%s: invalid number '%s' (decimal, signed by '-' only: no '+', "
                        "no hexadecimal)", option, text);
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

int cli_getopt_error(int c, char **argv, const struct option *longopts)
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
    if (strncmp(name, "--", 2) == 0 && name[2] != '\0' && longopts != NULL) {
        /* getopt_long takes a unique prefix (--siz is --size); a prefix of
         * several is ambiguous, not unknown: list them. */
        char list[512] = "";
        size_t used = 0, plen = strlen(name + 2);
        int matches = 0;
        const struct option *o;
        for (o = longopts; o->name != NULL; ++o)
            if (strncmp(o->name, name + 2, plen) == 0) {
                int k = snprintf(list + used, sizeof list - used, "%s--%s", matches ? ", " : "",
                                 o->name);
                if (k > 0 && (size_t)k < sizeof list - used)
                    used += (size_t)k;
                ++matches;
            }
        if (matches > 1)
            return cli_usage_error("option '%s' is ambiguous; it could be %s", name, list);
    }
    return cli_usage_error("unknown option '%s'", name);
}

const char *cli_env(const char *name, char *buf, size_t cap)
{
    const char *env = getenv(name);
    size_t n;
    if (env == NULL)
        return NULL;
    while (isspace((unsigned char)*env))
        env++;
    n = strlen(env);
    while (n > 0 && isspace((unsigned char)env[n - 1]))
        n--;
    if (n == 0)
        return NULL;
    if (n >= cap)
        return env;   /* longer than any value the variable takes: said as it is */
    memcpy(buf, env, n);
    buf[n] = '\0';
    return buf;
}

double cli_now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

void cli_format_duration(double ms, char *buf, size_t len)
{
    if (ms < 1e3)
        snprintf(buf, len, "%.3g ms", ms);
    else if (ms < 60e3)
        snprintf(buf, len, "%.3g s", ms / 1e3);
    else if (ms < 3600e3)
        snprintf(buf, len, "%.0f min %02.0f s", floor(ms / 60e3), floor(fmod(ms / 1e3, 60.0)));
    else if (ms < 86400e3 * 2)
        snprintf(buf, len, "%.0f h %02.0f min", floor(ms / 3600e3), floor(fmod(ms / 60e3, 60.0)));
    else
        snprintf(buf, len, "%.3g days", ms / 86400e3);
}

int cli_parse_positive(const char *option, const char *text, double max, int max_inclusive,
                       double *out)
{
    double v;
    if (cli_parse_double(option, text, -HUGE_VAL, HUGE_VAL, &v) != 0)
        return -1;
    if (!(v > 0.0) || v > max || (!max_inclusive && v == max)) {
        if (isinf(max))
            cli_usage_error("%s: %s is out of range (must be > 0)", option, text);
        else
            cli_usage_error("%s: %s is out of range (must be > 0 and %s %g)", option, text,
                            max_inclusive ? "<=" : "<", max);
        return -1;
    }
    *out = v;
    return 0;
}

int cli_parse_double_list(const char *option, const char *text, double min, double max,
                          const char *const *names, double *out, int capacity, int *count)
{
    const size_t len = strlen(text);
    char *buf = malloc(len + 1);
    char label[160];
    char *item;
    int n = 0, rc = 0;
    if (buf == NULL) {
        /* Not a usage error: exit 1 at once (nothing is written yet). */
        cli_error("%s: out of memory", option);
        exit(CLI_EXIT_FAILURE);
    }
    memcpy(buf, text, len + 1);
    item = buf;
    for (;;) {
        char *comma = strchr(item, ',');
        if (comma != NULL)
            *comma = '\0';
        if (n == capacity) {
            cli_usage_error("%s: more than %d comma-separated values in '%s'", option,
                            capacity, text);
            rc = -1;
            break;
        }
        if (names != NULL)
            snprintf(label, sizeof label, "%s (%s)", option, names[n]);
        else
            snprintf(label, sizeof label, "%s (value %d)", option, n + 1);
        if (cli_parse_double(label, item, min, max, &out[n]) != 0) {
            rc = -1;
            break;
        }
        ++n;
        if (comma == NULL)
            break;
        item = comma + 1;
    }
    free(buf);
    if (rc == 0)
        *count = n;
    return rc;
}

int cli_parse_size(const char *option, const char *text, size_t *width, size_t *height)
{
    const char *x = strchr(text, 'x');
    char part[64], label[96];
    long w, h;
    size_t len;
    if (x == NULL || x == text || x[1] == '\0' || (size_t)(x - text) >= sizeof part) {
        cli_usage_error("%s: expected WIDTHxHEIGHT, e.g. 256x128, got '%s'", option, text);
        return -1;
    }
    len = (size_t)(x - text);
    memcpy(part, text, len);
    part[len] = '\0';
    snprintf(label, sizeof label, "%s (width)", option);
    if (cli_parse_long(label, part, 1, (long)WT_MAX_SIDE, &w) != 0)
        return -1;
    snprintf(label, sizeof label, "%s (height)", option);
    if (cli_parse_long(label, x + 1, 1, (long)WT_MAX_SIDE, &h) != 0)
        return -1;
    if ((size_t)w * (size_t)h > WT_MAX_PIXELS) {
        cli_usage_error("%s: %s is %zu pixels; at most %zu (2^28) are supported", option, text,
                        (size_t)w * (size_t)h, (size_t)WT_MAX_PIXELS);
        return -1;
    }
    *width = (size_t)w;
    *height = (size_t)h;
    return 0;
}
