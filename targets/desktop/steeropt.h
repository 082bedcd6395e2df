/* steeropt.h - what build/steeropt's subcommands share: the common options,
 * the command line (sim/ms_cli option tables), the output directory, the run
 * harness (GA with progress, per-generation CSV, checkpoint and resume,
 * fitness plot) and the vehicle of the run.
 *
 * One file per subcommand (steeropt_turn.c, steeropt_dlc.c,
 * steeropt_calibrate.c, steeropt_sweep.c, steeropt_strategies.c, steeropt_sphere.c, steeropt_axles.c), steeropt.c
 * dispatches; docs/DEVELOPING.md ("How to add a study") walks through a new one.
 */
#ifndef STEEROPT_H
#define STEEROPT_H

#include <stddef.h>
#include <stdint.h>

#include "ms_ckpt.h"
#include "ms_cli.h"
#include "ms_ga.h"
#include "ms_atomic_file.h"
#include "ms_ga_pool.h"
#include "ms_outdir.h"
#include "ms_vehicle.h"

#define USAGE_ERR MS_CLI_USAGE   /* exit status of a usage error */
#define PARSED_HELP MS_CLI_HELP  /* parse_cmdline: --help printed, exit 0 */
#define ARRAY_LEN(a) (sizeof(a) / sizeof((a)[0]))

/* Options every subcommand shares, and the run's vehicle. */
typedef struct {
    ms_ga_settings set;
    unsigned threads;
    const char *out_dir;
    const char *resume_dir;
    int ga_flags_given;          /* a GA setting was given (refused with --resume) */
    int max_gen_given;           /* --max-gen N given: with --resume it raises the run's limit */
    const char *vehicle_path;    /* --vehicle FILE (NULL: the built-in reference 8x8) */
    int quiet;
    const ms_vehicle_params *vehicle;  /* the run's vehicle (setup_vehicle) */
    ms_vehicle_params vehicle_buf;
    char vehicle_path_buf[sizeof ((ms_ckpt_kv *)0)->value];   /* a checkpoint's vehicle extra fits */
    int any_axles;               /* set by a subcommand before setup_vehicle: any axle count the core
                                    allows (2 .. MS_MAX_AXLES), not only 4 */
} common_opts;

/* ms_opt.flags of a subcommand's own options. */
#define SO_PROBLEM 1u            /* part of the problem setup: refused with --resume like a GA setting */
#define SO_NOT_WITH_RESUME 2u    /* refused together with --resume */
#define SO_MAX_CMD_OPTS 16

/* The GA's defaults (the thesis's basic GA), no directories, the built-in vehicle. */
void common_defaults(common_opts *c);

/* The command line of subcommand cmd: the common options, --help (help, then
 * the common options' help, on stdout), the command's own opts.  With
 * --resume, the checkpoint header into *h and its settings into *c (h NULL: the
 * command cannot resume).  Returns 0, PARSED_HELP or the exit code of an error
 * already reported. */
int parse_cmdline(int argc, char **argv, const char *cmd, const char *help, const ms_opt *opts, size_t n_opts,
                  common_opts *c, ms_ckpt_header *h);

/* parse_cmdline for a command with a checkpoint of its own: with --resume only the
 * problem-defining options are refused; the caller reads the checkpoint. */
int parse_cmdline_own_resume(int argc, char **argv, const char *cmd, const char *help, const ms_opt *opts,
                             size_t n_opts, common_opts *c);

/* The vehicle of the run: --vehicle FILE (or the checkpoint's) or the built-in
 * one, into c->vehicle; 4 axles, or 2 .. MS_MAX_AXLES with c->any_axles; 0 or
 * USAGE_ERR after a message. */
int setup_vehicle(common_opts *c);

/* The message for a vehicle the 8-gene problems cannot take; returns 1. */
int need_4_axles(void);

/* ms_opt parsers of the 8 maximum angles into an int32_t[8] (thesis mdeg): --angles L1,..,R4 (deg)
 * and --config original|FILE (METHOD.md 1.1 or a steeropt best.cfg); USAGE_ERR after a message
 * prefixed by prog. */
int so_opt_angles(const char *prog, const char *opt, const char *val, void *dst);
int so_opt_config(const char *prog, const char *opt, const char *val, void *dst);

/* A number lo..hi for option opt (the message of sim/ms_cli). */
int parse_f(const char *opt, const char *s, double lo, double hi, double *v);

/* Room for any output path: ms_outdir_open refuses a directory that leaves less. */
#define PATH_CAP (MS_ATOMIC_PATH_MAX + 64)

/* The --out (or --resume: opt) directory, created, locked for this run and
 * cleaned of killed writers' temp files (sim/ms_outdir.h); 0, or -1 after a
 * message naming it. */
int open_out_dir(ms_outdir *od, const char *opt, const char *dir, int quiet);

/* "dir/name" into buf[len]; 0, or -1 after a message when it does not fit (never cut). */
int path_in(char *buf, size_t len, const char *dir, const char *name);

/* Keep the header and the rows of generations <= gen of the CSV at path (a resume drops what
 * its checkpoint does not cover); temp + rename.  0, or -1 with errno. */
int csv_truncate(const char *path, uint32_t gen);

/* Monotonic seconds (progress rates and wall times). */
double now_s(void);

/* Ctrl-C (SIGINT/SIGTERM) from now on ends the run after the current generation. */
void stop_on_signals(void);
int stop_requested(void);

/* ---- the run harness ------------------------------------------------------ */

#define MS_MAX_REPORT_FILES 4

typedef struct app app;
struct app {
    const char *name;            /* checkpoint problem name */
    ms_ga_problem prob;
    const char *(*gene_name)(unsigned k);
    ms_ckpt_kv extra[MS_CKPT_MAX_EXTRA];
    uint32_t n_extra;
    /* after the run: print the best individual's figures and write its files */
    int (*report)(app *a, const ms_ga *ga, const char *dir);
    const char *files[MS_MAX_REPORT_FILES + 1];   /* the files report writes (NULL-terminated):
                                                     what --resume of a complete run lists */
    void *ctx;
};

/* The run's app: its checkpoint problem name, the problem, how its genes are
 * named, the report after the run (may be NULL) and its context, and the
 * vehicle extra every problem records (its absolute path); 0, or -1 after a
 * message when that path cannot be resolved or recorded. */
int app_init(app *a, const char *name, const common_opts *c, const ms_ga_problem *prob,
              const char *(*gene_name)(unsigned k), int (*report)(app *a, const ms_ga *ga, const char *dir),
              void *ctx);

/* One key = value of the checkpoint header (and of the key=value output); 0, or
 * -1 after a message when it does not fit the checkpoint format (never cut). */
int add_extra(app *a, const char *key, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

/* Run the GA of a with c's settings in --out DIR (default_dir without one) or
 * --resume DIR: progress on stderr, generations.csv, checkpoint.txt,
 * fitness.svg, the key=value summary, then a->report.  The exit status. */
int run_ga(app *a, common_opts *c, const char *default_dir);

/* What one quiet GA run found. */
typedef struct {
    double genes[MS_GA_MAX_GENES];   /* the best individual */
    ms_ga_eval best;
    uint32_t generations;
    uint64_t evaluations;
    ms_ga_termination term;
} quiet_run;

/* One GA run to its end without files (the sweep); 0, or -1 (failure or Ctrl-C). */
int run_quiet(const ms_ga_settings *set, const ms_ga_problem *prob, ms_ga_pool *pool, quiet_run *out);

/* ---- shards of a study (--shard I/N) and their merge ---------------------------- */

/* The files a front study writes in its directory (steeropt_front.c). */
#define FRONT_CKPT_FILE "checkpoint.txt"
#define FRONT_CSV_FILE "generations.csv"
#define FRONT_CHECKS_FILE "front_checks.txt"
#define FRONT_SHARD_FILE "shard.txt"
/* The sweep's record of its runs, what a sweep shard leaves (steeropt_sweep.c). */
#define SWEEP_RUNS_FILE "sweep_runs.txt"

/* Join the shards in dirs[n] of one front study (front_merge) or one sweep (sweep_merge) into
 * out_dir: the files and the report of the unsharded run (html_path: the front's report page,
 * NULL = none).  The exit status. */
int front_merge(const char *const *dirs, uint32_t n, const char *out_dir, const char *html_path, unsigned threads,
                int quiet);
int sweep_merge(const char *const *dirs, uint32_t n, const char *out_dir, unsigned threads, int quiet);

/* ---- the subcommands (argv[0] is the command) -------------------------------- */

int cmd_turn(int argc, char **argv);
int cmd_dlc(int argc, char **argv);
int cmd_calibrate(int argc, char **argv);
int cmd_sweep(int argc, char **argv);
int cmd_strategies(int argc, char **argv);
int cmd_sphere(int argc, char **argv);
int cmd_front(int argc, char **argv);
int cmd_merge(int argc, char **argv);
int cmd_axles(int argc, char **argv);

#endif
