/* ms_cli.c - the shared command-line layer, see ms_cli.h. */
#include "ms_cli.h"

#include "ms_atomic_file.h"
#include "ms_textfile.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

int ms_cli_bad_value(const char *prog, const char *opt, const char *val, const char *allowed)
{
    char vis[600];
    fprintf(stderr, "%s: %s = '%s' is not allowed (allowed: %s)\n", prog, opt,
            val ? ms_text_visible(val, vis, sizeof vis) : "(missing)", allowed);
    return MS_CLI_USAGE;
}

int ms_cli_args_ok(const char *prog, int argc, char **argv)
{
    char err[600];
    if (ms_text_args_ok(argc, argv, err, sizeof err) == 0)
        return 0;
    fprintf(stderr, "%s: %s\n", prog, err);
    return MS_CLI_USAGE;
}

int ms_cli_outputs_ok(const char *prog, const char *const *paths, const char *const *opts, size_t n)
{
    for (size_t k = 0; k < n; k++) {
        char why[400];
        if (paths[k] && ms_atomic_check_target(paths[k], why, sizeof why) != 0) {
            fprintf(stderr, "%s: %s: %s: %s\n", prog, opts[k], paths[k], why);
            return MS_CLI_USAGE;
        }
    }
    return 0;
}

int ms_cli_number(const char *prog, const char *opt, const char *s, double lo, double hi, const char *allowed,
                  double *out)
{
    char range[96];
    if (!allowed) {
        snprintf(range, sizeof range, "a number in %g .. %g", lo, hi);
        allowed = range;
    }
    double x = 0.0;
    if (!s || ms_text_number(s, &x) != 0 || x < lo || x > hi)   /* the one decimal grammar */
        return ms_cli_bad_value(prog, opt, s, allowed);
    *out = x;
    return 0;
}

int ms_cli_u64(const char *prog, const char *opt, const char *s, uint64_t lo, uint64_t hi, const char *allowed,
               uint64_t *out)
{
    char range[96];
    if (!allowed) {
        snprintf(range, sizeof range, "an integer in %llu .. %llu", (unsigned long long)lo, (unsigned long long)hi);
        allowed = range;
    }
    uint64_t x = 0;
    if (!s || ms_text_uint(s, lo, hi, &x) != 0)   /* decimal digits only */
        return ms_cli_bad_value(prog, opt, s, allowed);
    *out = x;
    return 0;
}

int ms_cli_numbers(const char *s, double *v, int max)
{
    return ms_text_numbers(s, v, max);
}

int ms_cli_choice(const char *choices, const char *v)
{
    if (!v)
        return -1;
    const size_t n = strlen(v);
    for (int k = 0;; k++) {
        const char *e = strchr(choices, ',');
        const size_t len = e ? (size_t)(e - choices) : strlen(choices);
        if (len == n && !strncmp(choices, v, n))
            return k;
        if (!e)
            return -1;
        choices = e + 1;
        while (*choices == ' ')
            choices++;
    }
}

static int parse_one(const char *prog, const ms_opt *p, const char *o, const char *v)
{
    uint64_t u;
    int k;
    switch (p->kind) {
    case MS_OPT_FLAG:
        *(int *)p->dst = 1;
        return 0;
    case MS_OPT_STRING:
        if (!*v)
            return ms_cli_bad_value(prog, o, v, p->allowed ? p->allowed : "a non-empty value");
        *(const char **)p->dst = v;
        return 0;
    case MS_OPT_U64:
        return ms_cli_u64(prog, o, v, p->ulo, p->uhi, p->allowed, p->dst);
    case MS_OPT_UINT:
        if (ms_cli_u64(prog, o, v, p->ulo, p->uhi, p->allowed, &u))
            return MS_CLI_USAGE;
        *(unsigned *)p->dst = (unsigned)u;
        return 0;
    case MS_OPT_DOUBLE:
        return ms_cli_number(prog, o, v, p->lo, p->hi, p->allowed, p->dst);
    case MS_OPT_CHOICE:
        if ((k = ms_cli_choice(p->allowed, v)) < 0)
            return ms_cli_bad_value(prog, o, v, p->allowed);
        *(int *)p->dst = k;
        return 0;
    case MS_OPT_CUSTOM:
        return p->parse(prog, o, v, p->dst) ? MS_CLI_USAGE : 0;
    }
    return MS_CLI_USAGE;
}

int ms_cli_parse(const char *prog, int argc, char **argv, int first, const ms_opt *opts, size_t n,
                 void (*help)(FILE *f, const void *ctx), const void *help_ctx, bool *seen)
{
    if (ms_cli_args_ok(prog, argc, argv))
        return MS_CLI_USAGE;
    for (int i = first; i < argc; i++) {
        const char *o = argv[i];
        if (help && (!strcmp(o, "--help") || !strcmp(o, "-h"))) {
            help(stdout, help_ctx);
            return MS_CLI_HELP;
        }
        size_t k = 0;
        while (k < n && strcmp(o, opts[k].name))
            k++;
        if (k == n) {
            fprintf(stderr, "%s: unknown option '%s' (see --help)\n", prog, o);
            return MS_CLI_USAGE;
        }
        const char *v = NULL;
        if (opts[k].kind != MS_OPT_FLAG) {
            if (i + 1 >= argc) {
                fprintf(stderr, "%s: %s needs a value (see --help)\n", prog, o);
                return MS_CLI_USAGE;
            }
            v = argv[++i];
        }
        if (parse_one(prog, &opts[k], o, v))
            return MS_CLI_USAGE;
        if (seen)
            seen[k] = true;
        if (opts[k].given)
            *opts[k].given = 1;
    }
    return 0;
}

int ms_cli_dispatch(const char *prog, int argc, char **argv, const ms_cli_command *cmds, size_t n,
                    void (*usage)(FILE *f))
{
    if (argc < 2) {
        usage(stderr);
        return MS_CLI_USAGE;
    }
    if (ms_cli_args_ok(prog, argc, argv))
        return MS_CLI_USAGE;
    if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) {
        usage(stdout);
        return 0;
    }
    for (size_t k = 0; k < n; k++)
        if (!strcmp(argv[1], cmds[k].name)) {
            const int rc = cmds[k].main(argc - 1, argv + 1);
            fflush(stdout);
            return rc;
        }
    fprintf(stderr, "%s: unknown command '%s' (allowed:", prog, argv[1]);
    for (size_t k = 0; k < n; k++)
        fprintf(stderr, "%s %s", k ? "," : "", cmds[k].name);
    fprintf(stderr, ")\n");
    return MS_CLI_USAGE;
}
