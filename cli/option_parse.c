/* The one option parser of the wavetex commands, and their --help option
 * lines, both from the table (cli/option_table.c).
 *
 * cli_options_parse builds getopt_long's array from the rows that the
 * command takes, in the table's order, and parses each argument with the
 * cli_parse_* function of its row's kind as getopt_long returns it, so the
 * first bad option given is the one reported. Nothing is allocated: the
 * array and the values have a slot per row. */
#include "option_table.h"

#include <getopt.h>
#include <string.h>

/* getopt_long's value for a row: above every character ('h' is --help). */
#define ROW_VAL(id) (256 + (int)(id))

/* Parses one argument into v; 0, or -1 after a usage message. */
static int parse_value(const cli_opt_row *r, const char *option, const char *arg,
                       cli_opt_value *v, cli_opts *all)
{
    switch (r->kind) {
    case CLI_KIND_LONG:
        return cli_parse_long(option, arg, (long)r->min, (long)r->max, &v->l);
    case CLI_KIND_DOUBLE:
        return cli_parse_double(option, arg, r->min, r->max, &v->d);
    case CLI_KIND_POSITIVE:
        return cli_parse_positive(option, arg, r->max, r->max_inclusive, &v->d);
    case CLI_KIND_CHOICE:
        return cli_parse_choice(option, arg, r->choices, &v->choice);
    case CLI_KIND_LIST:
        return cli_parse_double_list(option, arg, r->min, r->max, r->choices, v->list,
                                     r->capacity, &v->count);
    case CLI_KIND_SIZE:
        return cli_parse_size(option, arg, &v->w, &v->h);
    case CLI_KIND_CUSTOM:
        return r->parse(option, arg, v, all);
    default: /* a flag, a string: nothing to check */
        return 0;
    }
}

int cli_options_parse(int argc, char **argv, unsigned command, void (*help)(FILE *f),
                      cli_opts *o)
{
    struct option longopts[CLI_O_COUNT + 1];
    int id, n = 0, c;
    memset(o, 0, sizeof *o);
    for (id = 0; id < CLI_O_COUNT; ++id) {
        const cli_opt_row *r = &cli_option_rows[id];
        if (r->name == NULL || !(r->commands & command))
            continue;
        longopts[n].name = r->name;
        longopts[n].has_arg = r->metavar != NULL ? required_argument : no_argument;
        longopts[n].flag = NULL;
        longopts[n].val = r->kind == CLI_KIND_HELP ? 'h' : ROW_VAL(id);
        ++n;
    }
    memset(&longopts[n], 0, sizeof longopts[n]);
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":h", longopts, NULL)) != -1) {
        const cli_opt_row *r;
        char option[64];
        if (c == 'h') {
            help(stdout);
            return CLI_EXIT_OK;
        }
        if (c < ROW_VAL(0))
            return cli_getopt_error(c, argv, longopts);
        id = c - ROW_VAL(0);
        r = &cli_option_rows[id];
        snprintf(option, sizeof option, "--%s", r->name);
        if (parse_value(r, option, optarg, &o->v[id], o) != 0)
            return CLI_EXIT_USAGE;
        o->v[id].given++;
        o->v[id].arg = optarg;
    }
    return CLI_OPTS_PARSED;
}

int cli_options_no_operands(int argc, char **argv)
{
    if (optind < argc)
        return cli_usage_error("unexpected argument '%s'", argv[optind]);
    return CLI_EXIT_OK;
}

/* The help text, each "%g" replaced by the next of the row's values and
 * each line after the first indented to column 22. */
static void print_help_text(FILE *f, const cli_opt_row *r)
{
    double values[CLI_HELP_VALUES_MAX];
    int next = 0;
    const char *p;
    if (r->help_values != NULL)
        r->help_values(values);
    for (p = r->help; *p != '\0'; ++p) {
        if (p[0] == '%' && p[1] == 'g' && next < CLI_HELP_VALUES_MAX) {
            fprintf(f, "%g", values[next++]);
            ++p;
        } else if (*p == '\n') {
            fprintf(f, "\n%22s", "");
        } else {
            fputc(*p, f);
        }
    }
    fputc('\n', f);
}

void cli_options_help(FILE *f, const cli_opt *list)
{
    for (; *list != CLI_O_END; ++list) {
        const cli_opt_row *r = &cli_option_rows[*list];
        char label[64];
        if (r->label != NULL)
            snprintf(label, sizeof label, "%s", r->label);
        else
            snprintf(label, sizeof label, "--%s%s%s", r->name, r->metavar ? " " : "",
                     r->metavar ? r->metavar : "");
        /* A label too long for the column keeps its text on its line. */
        fprintf(f, "  %-19s%s", label, strlen(label) > 19 ? "  " : " ");
        print_help_text(f, r);
    }
}

long cli_opt_long(const cli_opts *o, cli_opt id, long dflt)
{
    return o->v[id].given ? o->v[id].l : dflt;
}

double cli_opt_double(const cli_opts *o, cli_opt id, double dflt)
{
    return o->v[id].given ? o->v[id].d : dflt;
}

int cli_opt_index(const cli_opts *o, cli_opt id, int dflt)
{
    return o->v[id].given ? o->v[id].choice : dflt;
}

const char *cli_opt_string(const cli_opts *o, cli_opt id, const char *dflt)
{
    return o->v[id].given ? o->v[id].arg : dflt;
}

int cli_opt_given(const cli_opts *o, cli_opt id)
{
    return o->v[id].given > 0;
}

const char *const *cli_opt_choices(cli_opt id)
{
    return cli_option_rows[id].choices;
}
