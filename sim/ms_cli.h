/* ms_cli.h - the command-line layer every program shares: options from a
 * table, numbers and lists, and one message format for bad input.
 *
 * Every program (steersim, steeropt, steerd, steerplant) declares its options
 * as a table of ms_opt and parses argv with ms_cli_parse: an unknown option,
 * a missing value or a value outside what is allowed gives one line on
 * stderr,
 *
 *     PROG: OPT = 'VALUE' is not allowed (allowed: WHAT)
 *     PROG: unknown option 'OPT' (see --help)
 *     PROG: OPT needs a value (see --help)
 *
 * and exit status MS_CLI_USAGE (2).  Numbers follow the one decimal grammar of
 * sim/ms_textfile.h (no hex, inf or nan; finite; lists read whole); integers
 * are decimal digits only.  An argument holding a control byte is refused first.  Maximum wheel
 * angles have their own policy in sim/ms_steercfg.h.
 */
#ifndef MS_CLI_H
#define MS_CLI_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#define MS_CLI_USAGE 2       /* exit status of a usage error */
#define MS_CLI_HELP (-1)     /* ms_cli_parse: --help was printed (exit 0) */

typedef enum {
    MS_OPT_FLAG,             /* no value: *(int *)dst = 1 */
    MS_OPT_STRING,           /* *(const char **)dst = the value */
    MS_OPT_U64,              /* integer ulo .. uhi into uint64_t */
    MS_OPT_UINT,             /* integer ulo .. uhi into unsigned */
    MS_OPT_DOUBLE,           /* number lo .. hi into double */
    MS_OPT_CHOICE,           /* one of the words of allowed ("a, b"): its index into int */
    MS_OPT_CUSTOM            /* parse(prog, opt, value, dst) */
} ms_opt_kind;

typedef struct {
    const char *name;        /* "--speed" */
    ms_opt_kind kind;
    void *dst;
    uint64_t ulo, uhi;       /* MS_OPT_U64, MS_OPT_UINT */
    double lo, hi;           /* MS_OPT_DOUBLE */
    const char *allowed;     /* MS_OPT_CHOICE: the words; otherwise what messages call allowed
                                (NULL: "a number in LO .. HI" / "an integer in LO .. HI") */
    int (*parse)(const char *prog, const char *opt, const char *val, void *dst);  /* 0, or a message printed */
    int *given;              /* optional: set to 1 when the option appears */
    unsigned flags;          /* the program's own marks, unused here */
} ms_opt;

/* 0 when no argument holds a control byte, else the message ("PROG: argument N
 * '...\x1b...' holds a control byte") and MS_CLI_USAGE: ms_cli_parse and
 * ms_cli_dispatch check first, so no escape sequence is ever echoed. */
int ms_cli_args_ok(const char *prog, int argc, char **argv);

/* The output files of a run, checked before it starts (sim/ms_atomic_file.h:
 * absent or a regular file, in a directory that exists): paths[k] (NULL: not
 * given) for option opts[k].  0, or "PROG: OPT: PATH: why" and MS_CLI_USAGE. */
int ms_cli_outputs_ok(const char *prog, const char *const *paths, const char *const *opts, size_t n);

/* Print "PROG: OPT = 'VAL' is not allowed (allowed: ALLOWED)" (VAL made visible); returns MS_CLI_USAGE. */
int ms_cli_bad_value(const char *prog, const char *opt, const char *val, const char *allowed);

/* s as a finite number in lo..hi into *out; 0, or the message (allowed: the
 * range text, NULL for "a number in LO .. HI") and MS_CLI_USAGE. */
int ms_cli_number(const char *prog, const char *opt, const char *s, double lo, double hi, const char *allowed,
                  double *out);

/* s as an unsigned decimal integer in lo..hi into *out; 0, or the message and MS_CLI_USAGE. */
int ms_cli_u64(const char *prog, const char *opt, const char *s, uint64_t lo, uint64_t hi, const char *allowed,
               uint64_t *out);

/* s as a comma-separated list of numbers into v[max]: the count, or -1 when
 * an item is not a number or there are more than max. */
int ms_cli_numbers(const char *s, double *v, int max);

/* Parse argv[first .. argc) against opts[n]: --help or -h calls help(stdout,
 * help_ctx) and returns MS_CLI_HELP; seen (optional, n entries) marks the
 * options given.  Returns 0, or MS_CLI_USAGE after the message. */
int ms_cli_parse(const char *prog, int argc, char **argv, int first, const ms_opt *opts, size_t n,
                 void (*help)(FILE *f, const void *ctx), const void *help_ctx, bool *seen);

/* A subcommand: `PROG NAME [options]` runs main(argc - 1, argv + 1) (argv[0] = NAME). */
typedef struct {
    const char *name;
    int (*main)(int argc, char **argv);
} ms_cli_command;

/* The top level of a program with subcommands: no command prints the usage
 * (usage) on stderr, exit MS_CLI_USAGE; --help / -h prints it on stdout, exit
 * 0; an unknown command is named with the allowed ones.  Returns the exit
 * status (the command's, stdout flushed). */
int ms_cli_dispatch(const char *prog, int argc, char **argv, const ms_cli_command *cmds, size_t n,
                    void (*usage)(FILE *f));

/* The index of v among the comma-separated words of choices ("a, b"), -1 if none. */
int ms_cli_choice(const char *choices, const char *v);

#endif
