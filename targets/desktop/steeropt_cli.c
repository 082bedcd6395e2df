/* steeropt_cli.c - steeropt's common options and command line (on sim/ms_cli),
 * the output directory, the run's vehicle, Ctrl-C (steeropt.h). */
/* realpath() is XSI */
#define _XOPEN_SOURCE 700

#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "ms_cfgfile.h"
#include "ms_steercfg.h"
#include "ms_vehfile.h"
#include "steeropt.h"

static volatile sig_atomic_t g_stop = 0;

static void on_signal(int sig)
{
    (void)sig;
    g_stop = 1;
}

void stop_on_signals(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
}

int stop_requested(void) { return g_stop != 0; }

double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int parse_f(const char *opt, const char *s, double lo, double hi, double *v)
{
    char allowed[96];
    snprintf(allowed, sizeof allowed, "number %g .. %g", lo, hi);
    return ms_cli_number("steeropt", opt, s, lo, hi, allowed, v);
}

int so_opt_angles(const char *prog, const char *opt, const char *val, void *dst)
{
    char err[800];
    (void)opt;
    if (ms_steercfg_parse_deg(val, 4, dst, err, sizeof err) != 0) {
        fprintf(stderr, "%s: %s\n", prog, err);
        return USAGE_ERR;
    }
    return 0;
}

int so_opt_config(const char *prog, const char *opt, const char *val, void *dst)
{
    (void)opt;
    int32_t *mdeg = dst;
    if (val && !strcmp(val, "original")) {
        memcpy(mdeg, ms_maxangles_original.thesis_mdeg, 8 * sizeof *mdeg);
        return 0;
    }
    char err[800];
    if (!val || ms_steercfg_from_args(NULL, val, 4, NULL, mdeg, err, sizeof err) != 0) {
        fprintf(stderr, "%s: %s\n", prog, val ? err : "--config: missing value");
        return USAGE_ERR;
    }
    return 0;
}

static const char common_help[] =
    "GA settings (defaults: the thesis's basic GA):\n"
    "  --pop N              population, 4..4096 (default 20)\n"
    "  --selection NAME     fittest-half (default), random, roulette, tournament\n"
    "  --pairing NAME       fittest, random (default), weighted-random\n"
    "  --mating NAME        single-point (default), two-point, single-station, sbx\n"
    "  --mutation NAME      reset (default), gauss, polynomial\n"
    "  --mutation-rate N    genes mutated per individual (default 1)\n"
    "  --elite N            individuals passed unchanged (default 1)\n"
    "  --tournament N       tournament size (default 2)\n"
    "  --max-gen N          stop when the generation count reaches N (default 100)\n"
    "  --stall-gen N        stop when the best is unchanged N generations (default 50, 0 = off)\n"
    "  --avg-target X|off   stop when the average fitness >= X (turn default -0.1)\n"
    "  --best-target X|off  stop when the best fitness >= X (default 0)\n"
    "  --seed N             generator seed (default 1)\n"
    "  --threads N          evaluation threads (default: the number of cores)\n"
    "  --out DIR            output directory (default build/steeropt-<command>)\n"
    "  --resume DIR         continue the run checkpointed in DIR (settings from the checkpoint;\n"
    "                       --max-gen N with it raises the run's generation limit)\n"
    "  --vehicle FILE       vehicle parameter file instead of the built-in reference 8x8\n"
    "  --quiet              no progress lines\n";

/* The options every subcommand shares: a table over c (flags: a GA setting,
 * given with --resume only by mistake). */
#define CO_GA 1u
static int co_selection(const char *prog, const char *opt, const char *v, void *dst)
{
    return ms_ga_selection_parse(v, dst) ? 0 : ms_cli_bad_value(prog, opt, v, ms_ga_selection_names());
}
static int co_pairing(const char *prog, const char *opt, const char *v, void *dst)
{
    return ms_ga_pairing_parse(v, dst) ? 0 : ms_cli_bad_value(prog, opt, v, ms_ga_pairing_names());
}
static int co_mating(const char *prog, const char *opt, const char *v, void *dst)
{
    return ms_ga_mating_parse(v, dst) ? 0 : ms_cli_bad_value(prog, opt, v, ms_ga_mating_names());
}
static int co_mutation(const char *prog, const char *opt, const char *v, void *dst)
{
    return ms_ga_mutation_parse(v, dst) ? 0 : ms_cli_bad_value(prog, opt, v, ms_ga_mutation_names());
}
/* --avg-target / --best-target X|off */
static int co_target(const char *opt, const char *v, bool *use, double *target)
{
    if (!strcmp(v, "off")) {
        *use = false;
        return 0;
    }
    if (parse_f(opt, v, -1e300, 1e300, target))
        return USAGE_ERR;
    *use = true;
    return 0;
}
static int co_avg(const char *prog, const char *opt, const char *v, void *dst)
{
    (void)prog;
    ms_ga_settings *s = dst;
    return co_target(opt, v, &s->use_avg_target, &s->avg_target);
}
static int co_best(const char *prog, const char *opt, const char *v, void *dst)
{
    (void)prog;
    ms_ga_settings *s = dst;
    return co_target(opt, v, &s->use_best_target, &s->best_target);
}
static int co_u32(const char *prog, const char *opt, const char *v, uint64_t lo, uint64_t hi, uint32_t *dst)
{
    uint64_t u;
    if (ms_cli_u64(prog, opt, v, lo, hi, NULL, &u))
        return USAGE_ERR;
    *dst = (uint32_t)u;
    return 0;
}
static int co_pop(const char *prog, const char *opt, const char *v, void *dst)
{
    return co_u32(prog, opt, v, 4, MS_GA_MAX_POP, &((ms_ga_settings *)dst)->pop);
}
static int co_rate(const char *prog, const char *opt, const char *v, void *dst)
{
    return co_u32(prog, opt, v, 0, MS_GA_MAX_GENES, &((ms_ga_settings *)dst)->mutation_rate);
}
static int co_elite(const char *prog, const char *opt, const char *v, void *dst)
{
    return co_u32(prog, opt, v, 0, MS_GA_MAX_POP, &((ms_ga_settings *)dst)->n_elite);
}
static int co_tournament(const char *prog, const char *opt, const char *v, void *dst)
{
    return co_u32(prog, opt, v, 2, 64, &((ms_ga_settings *)dst)->tournament_size);
}
static int co_max_gen(const char *prog, const char *opt, const char *v, void *dst)
{
    return co_u32(prog, opt, v, 1, 100000, &((ms_ga_settings *)dst)->max_gen);
}
static int co_stall_gen(const char *prog, const char *opt, const char *v, void *dst)
{
    return co_u32(prog, opt, v, 0, 100000, &((ms_ga_settings *)dst)->stall_gen);
}
static int co_seed(const char *prog, const char *opt, const char *v, void *dst)
{
    return ms_cli_u64(prog, opt, v, 0, UINT64_MAX, NULL, &((ms_ga_settings *)dst)->seed);
}

#define N_COMMON 18
static void common_table(common_opts *c, ms_opt t[N_COMMON])
{
    const ms_opt tab[N_COMMON] = {
        { .name = "--pop", .kind = MS_OPT_CUSTOM, .dst = &c->set, .parse = co_pop, .flags = CO_GA },
        { .name = "--selection", .kind = MS_OPT_CUSTOM, .dst = &c->set.selection, .parse = co_selection, .flags = CO_GA },
        { .name = "--pairing", .kind = MS_OPT_CUSTOM, .dst = &c->set.pairing, .parse = co_pairing, .flags = CO_GA },
        { .name = "--mating", .kind = MS_OPT_CUSTOM, .dst = &c->set.mating, .parse = co_mating, .flags = CO_GA },
        { .name = "--mutation", .kind = MS_OPT_CUSTOM, .dst = &c->set.mutation, .parse = co_mutation, .flags = CO_GA },
        { .name = "--mutation-rate", .kind = MS_OPT_CUSTOM, .dst = &c->set, .parse = co_rate, .flags = CO_GA },
        { .name = "--elite", .kind = MS_OPT_CUSTOM, .dst = &c->set, .parse = co_elite, .flags = CO_GA },
        { .name = "--tournament", .kind = MS_OPT_CUSTOM, .dst = &c->set, .parse = co_tournament, .flags = CO_GA },
        /* not CO_GA: with --resume it raises the checkpoint's limit */
        { .name = "--max-gen", .kind = MS_OPT_CUSTOM, .dst = &c->set, .parse = co_max_gen,
          .given = &c->max_gen_given },
        { .name = "--stall-gen", .kind = MS_OPT_CUSTOM, .dst = &c->set, .parse = co_stall_gen, .flags = CO_GA },
        { .name = "--avg-target", .kind = MS_OPT_CUSTOM, .dst = &c->set, .parse = co_avg, .flags = CO_GA },
        { .name = "--best-target", .kind = MS_OPT_CUSTOM, .dst = &c->set, .parse = co_best, .flags = CO_GA },
        { .name = "--seed", .kind = MS_OPT_CUSTOM, .dst = &c->set, .parse = co_seed, .flags = CO_GA },
        { .name = "--threads", .kind = MS_OPT_UINT, .dst = &c->threads, .ulo = 1, .uhi = MS_GA_POOL_MAX_THREADS },
        { .name = "--out", .kind = MS_OPT_STRING, .dst = &c->out_dir, .allowed = "a directory path" },
        { .name = "--resume", .kind = MS_OPT_STRING, .dst = &c->resume_dir,
          .allowed = "a directory holding checkpoint.txt" },
        { .name = "--vehicle", .kind = MS_OPT_STRING, .dst = &c->vehicle_path,
          .allowed = "a vehicle parameter file (data/ref8x8.veh format)", .flags = CO_GA },
        { .name = "--quiet", .kind = MS_OPT_FLAG, .dst = &c->quiet },
    };
    memcpy(t, tab, sizeof tab);
}

void common_defaults(common_opts *c)
{
    memset(c, 0, sizeof *c);
    ms_ga_settings_default(&c->set);
    c->vehicle = &ms_vehicle_ref8x8;
}

/* Resume: load the header, check the problem, take its settings. */
static int resume_header(common_opts *c, const char *problem, ms_ckpt_header *h)
{
    if (c->ga_flags_given) {
        fprintf(stderr, "steeropt: --resume takes the GA settings from the checkpoint; only --threads, "
                        "--quiet and --max-gen (raising the limit) may be given with it\n");
        return USAGE_ERR;
    }
    const uint32_t max_gen = c->set.max_gen;
    char path[PATH_CAP], err[1200];
    if (path_in(path, sizeof path, c->resume_dir, "checkpoint.txt"))
        return USAGE_ERR;
    if (ms_ckpt_read_header(path, h, err, sizeof err)) {
        struct stat st;
        const int none = stat(path, &st) != 0 && errno == ENOENT;
        fprintf(stderr, "steeropt: --resume %s: %s%s\n", c->resume_dir, err,
                none ? " (no generation was checkpointed there: nothing to resume; start it again)" : "");
        return 1;
    }
    if (strcmp(h->problem, problem)) {
        fprintf(stderr, "steeropt: --resume %s: checkpoint is of problem '%s', not '%s'\n", c->resume_dir,
                h->problem, problem);
        return USAGE_ERR;
    }
    c->set = h->set;
    if (c->max_gen_given) {
        if (max_gen < h->set.max_gen) {
            fprintf(stderr, "steeropt: --max-gen %u with --resume %s: the run's limit is %u; it can be raised, not "
                            "lowered\n", max_gen, c->resume_dir, h->set.max_gen);
            return USAGE_ERR;
        }
        c->set.max_gen = max_gen;
    }
    const char *veh = ms_ckpt_extra(h, "vehicle");
    if (!veh) {
        fprintf(stderr, "steeropt: --resume %s: the checkpoint has no extra 'vehicle'\n", c->resume_dir);
        return 1;
    }
    if (strcmp(veh, "builtin")) {
        snprintf(c->vehicle_path_buf, sizeof c->vehicle_path_buf, "%s", veh);   /* fits: the size of an extra */
        c->vehicle_path = c->vehicle_path_buf;
    }
    return 0;
}

typedef struct {
    const char *help;
} help_text;

static void print_help(FILE *f, const void *ctx)
{
    fputs(((const help_text *)ctx)->help, f);
    fputs(common_help, f);
}

/* parse_cmdline and parse_cmdline_own_resume: own_resume leaves the checkpoint to the caller. */
static int parse_any(int argc, char **argv, const char *cmd, const char *help, const ms_opt *opts, size_t n_opts,
                     common_opts *c, ms_ckpt_header *h, int own_resume)
{
    if (n_opts > SO_MAX_CMD_OPTS)
        return 1;
    ms_opt all[N_COMMON + SO_MAX_CMD_OPTS];
    bool seen[N_COMMON + SO_MAX_CMD_OPTS] = { false };
    common_table(c, all);
    memcpy(all + N_COMMON, opts, n_opts * sizeof *opts);
    char prog[64];
    snprintf(prog, sizeof prog, "steeropt %s", cmd);
    const help_text ht = { help };
    const int r = ms_cli_parse(prog, argc, argv, 1, all, N_COMMON + n_opts, print_help, &ht, seen);
    if (r)
        return r;
    for (size_t k = 0; k < N_COMMON + n_opts; k++)
        if (seen[k] && (all[k].flags & (k < N_COMMON ? CO_GA : SO_PROBLEM)))
            c->ga_flags_given = 1;
    if (!c->resume_dir)
        return 0;
    if (!h && !own_resume) {
        fprintf(stderr, "steeropt %s: --resume is not supported (each run is short; rerun)\n", cmd);
        return USAGE_ERR;
    }
    for (size_t k = 0; k < n_opts; k++)
        if (seen[N_COMMON + k] && (opts[k].flags & SO_NOT_WITH_RESUME)) {
            fprintf(stderr, "steeropt: %s cannot be combined with --resume\n", opts[k].name);
            return USAGE_ERR;
        }
    if (own_resume) {
        if (c->max_gen_given) {
            fprintf(stderr, "steeropt %s: --max-gen cannot be combined with --resume here (the run's checks are made "
                            "for its final generation): rerun with --max-gen N\n", cmd);
            return USAGE_ERR;
        }
        if (c->ga_flags_given) {
            fprintf(stderr, "steeropt: --resume takes the settings from the checkpoint; only --threads, --quiet "
                            "and the output options may be given with it\n");
            return USAGE_ERR;
        }
        return 0;
    }
    return resume_header(c, cmd, h);
}

int parse_cmdline(int argc, char **argv, const char *cmd, const char *help, const ms_opt *opts, size_t n_opts,
                  common_opts *c, ms_ckpt_header *h)
{
    return parse_any(argc, argv, cmd, help, opts, n_opts, c, h, 0);
}

int parse_cmdline_own_resume(int argc, char **argv, const char *cmd, const char *help, const ms_opt *opts,
                             size_t n_opts, common_opts *c)
{
    return parse_any(argc, argv, cmd, help, opts, n_opts, c, NULL, 1);
}

int setup_vehicle(common_opts *c)
{
    c->vehicle = &ms_vehicle_ref8x8;
    if (!c->vehicle_path)
        return 0;
    char err[1024];
    c->vehicle_buf = ms_vehicle_ref8x8; /* the tire stays the built-in one unless the file names a .tir */
    if (ms_vehfile_load(c->vehicle_path, &c->vehicle_buf, err, sizeof err)) {
        fprintf(stderr, "steeropt: --vehicle: %s\n", err);
        return USAGE_ERR;
    }
    ms_vehicle_error ve;
    if (ms_vehicle_check(&c->vehicle_buf, &ve) != MS_VEH_OK) {
        fprintf(stderr, "steeropt: --vehicle %s: parameter %s is invalid (%s)\n", c->vehicle_path,
                ve.field ? ve.field : "?", ms_vehicle_status_name(ve.code));
        return USAGE_ERR;
    }
    if (c->any_axles && c->vehicle_buf.n_axles >= 2 && c->vehicle_buf.n_axles <= MS_MAX_AXLES) {
        c->vehicle = &c->vehicle_buf;
        return 0;
    }
    if (c->any_axles) {
        fprintf(stderr, "steeropt: --vehicle %s: %u axles (allowed: 2 .. %u)\n", c->vehicle_path,
                (unsigned)c->vehicle_buf.n_axles, (unsigned)MS_MAX_AXLES);
        return USAGE_ERR;
    }
    if (c->vehicle_buf.n_axles != 4) {
        fprintf(stderr, "steeropt: --vehicle %s: %u axles (allowed: 4, the 8-gene problems)\n", c->vehicle_path,
                (unsigned)c->vehicle_buf.n_axles);
        return USAGE_ERR;
    }
    c->vehicle = &c->vehicle_buf;
    return 0;
}

int need_4_axles(void)
{
    fprintf(stderr, "steeropt: the vehicle must have 4 axles\n");
    return 1;
}

/* ---- files ---------------------------------------------------------------- */

int open_out_dir(ms_outdir *od, const char *opt, const char *dir, int quiet)
{
    char err[1200];
    if (ms_outdir_open(od, dir, err, sizeof err) != 0) {
        fprintf(stderr, "steeropt: %s %s\n", opt, err);
        return -1;
    }
    if (od->stale_removed && !quiet)
        fprintf(stderr, "steeropt: %s: removed %d temp file(s) left by killed runs\n", dir, od->stale_removed);
    return 0;
}

int path_in(char *buf, size_t len, const char *dir, const char *name)
{
    const int n = snprintf(buf, len, "%s/%s", dir, name);
    if (n < 0 || (size_t)n >= len) {
        fprintf(stderr, "steeropt: %s/%s: path longer than %zu bytes\n", dir, name, len - 1);
        return -1;
    }
    return 0;
}
