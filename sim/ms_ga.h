/* ms_ga.h - a real-valued genetic algorithm (METHOD.md section 4) plus the
 * modern defaults (tournament selection, SBX crossover, bounded polynomial
 * mutation, feasibility-first ranking).
 *
 * Shape (CMSIS-DSP / libcanard style): the caller owns all memory.  Size it
 * with ms_ga_mem_size(), hand it to ms_ga_init(); nothing is allocated after
 * that and the generation loop (ms_ga_step) allocates nothing.
 *
 * One run = ms_ga_init -> ms_ga_start (generation 0: P evaluations) ->
 * ms_ga_step per generation (P - n_elite evaluations) until ms_ga_step
 * returns a termination reason.  After every call the population is ranked
 * (slot 0 = best) and plain data: ms_ckpt.h saves and restores it.
 *
 * Determinism: the GA's own random stream (ga->rng) is consumed only by the
 * thread calling ms_ga_step.  Evaluations get a seed ms_rng_derive(seed,
 * generation, slot) and write their result by slot, so a run is bit-identical
 * for any evaluator (serial or any number of threads).  Ranking ties are
 * broken by slot (a stable sort).
 *
 * One generation (thesis's order):
 *   1. selection: h = P/2 individuals (the n_elite best always among them);
 *   2. pairing + mating among those h: P - h offspring;
 *   3. next = elite (unchanged, not re-evaluated) + the other h - n_elite
 *      selected ("survivors") + offspring; survivors and offspring are mutated
 *      (mutation_rate genes each), clamped to bounds, snapped to the grid and
 *      repaired by the problem's hook; then evaluated and ranked.
 * Evaluations after G generations: P + (P - n_elite) G (thesis: n_elite = 1).
 */
#ifndef MS_GA_H
#define MS_GA_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "ms_rng.h"

typedef enum {
    MS_GA_SEL_FITTEST_HALF = 0, /* the best half by rank (thesis "basic") */
    MS_GA_SEL_RANDOM,           /* uniform, without replacement */
    MS_GA_SEL_ROULETTE,         /* fitness-proportional, without replacement */
    MS_GA_SEL_TOURNAMENT,       /* best of tournament_size uniform picks, without replacement */
    MS_GA_SEL_COUNT
} ms_ga_selection;

typedef enum {
    MS_GA_PAIR_FITTEST = 0,     /* neighbours in rank order: (1st,2nd), (3rd,4th), ... */
    MS_GA_PAIR_RANDOM,          /* two distinct uniform picks */
    MS_GA_PAIR_WEIGHTED,        /* two distinct fitness-proportional picks */
    MS_GA_PAIR_COUNT
} ms_ga_pairing;

typedef enum {
    MS_GA_MATE_SINGLE_POINT = 0, /* one cut (from the problem's cut points), swap tails */
    MS_GA_MATE_TWO_POINT,        /* two distinct cuts, swap the middle */
    MS_GA_MATE_SINGLE_STATION,   /* swap genes k and k+stride (one axle's pair) */
    MS_GA_MATE_SBX,              /* simulated binary crossover (Deb & Agrawal 1995), bounded */
    MS_GA_MATE_COUNT
} ms_ga_mating;

typedef enum {
    MS_GA_MUT_RESET = 0,        /* gene redrawn inside its limits (problem hook) */
    MS_GA_MUT_GAUSS,            /* gene + N(0, sigma) (problem hook may choose sigma) */
    MS_GA_MUT_POLYNOMIAL,       /* bounded polynomial mutation (Deb & Deb 2014) */
    MS_GA_MUT_COUNT
} ms_ga_mutation;

typedef enum {
    MS_GA_RUNNING = 0,
    MS_GA_TERM_BEST_TARGET,     /* best fitness reached best_target */
    MS_GA_TERM_AVG_TARGET,      /* average fitness reached avg_target */
    MS_GA_TERM_STALL,           /* best unchanged for stall_gen generations */
    MS_GA_TERM_MAX_GEN,         /* generation count reached max_gen */
    MS_GA_TERM_COUNT
} ms_ga_termination;

typedef enum {
    MS_GA_OK = 0,
    MS_GA_E_SETTINGS,           /* a setting outside its range (see ms_ga_check) */
    MS_GA_E_PROBLEM,            /* bounds/grid/cut points/stride inconsistent */
    MS_GA_E_MEMORY,             /* mem NULL or smaller than ms_ga_mem_size() */
    MS_GA_E_EVAL,               /* the evaluator reported an error */
    MS_GA_E_STATE               /* called out of order (step before start, after the end) */
} ms_ga_status;

typedef struct {
    uint32_t pop;               /* population P, 4..MS_GA_MAX_POP */
    uint32_t n_elite;           /* 0..P/2-1 passed unchanged (thesis 1) */
    ms_ga_selection selection;
    ms_ga_pairing pairing;
    ms_ga_mating mating;
    ms_ga_mutation mutation;
    uint32_t mutation_rate;     /* genes mutated per individual, 0..n_genes; polynomial: expected count */
    uint32_t tournament_size;   /* >= 2 */
    double sbx_eta;             /* SBX distribution index, > 0 (15 typical) */
    double pm_eta;              /* polynomial-mutation index, > 0 (20 typical) */
    uint32_t max_gen;           /* stop when the generation count reaches it; >= 1 */
    uint32_t stall_gen;         /* stop when the best is unchanged this long; 0 = off */
    bool use_avg_target;        /* stop when the average fitness >= avg_target */
    double avg_target;
    bool use_best_target;       /* stop when the best fitness >= best_target (feasible) */
    double best_target;
    uint64_t seed;
} ms_ga_settings;

#define MS_GA_MAX_POP 4096u
#define MS_GA_MAX_GENES 64u
#define MS_GA_MAX_CUTS 64u

/* Result of one evaluation.  violation > 0 marks an infeasible individual:
 * feasibility-first ranking puts every feasible one ahead of it, and orders
 * infeasible ones by violation (Deb 2000).  A NaN fitness ranks last. */
typedef struct {
    double fitness;             /* higher is fitter */
    double violation;           /* >= 0; 0 = feasible */
} ms_ga_eval;

/* The problem: genes, their bounds and grid, and optional hooks (NULL = the
 * generic default noted).  Hooks receive the GA's stream and run on the GA's
 * thread; eval may run on any thread concurrently and must be thread-safe. */
typedef struct {
    uint32_t n_genes;           /* 1..MS_GA_MAX_GENES */
    const double *lo;           /* per-gene lower bound */
    const double *hi;           /* per-gene upper bound, >= lo */
    const double *grid;         /* per-gene grid step (> 0), or NULL for continuous genes */
    /* Initial individual (default: each gene uniform on its grid inside its bounds). */
    void (*init)(void *ctx, ms_rng *rng, double *genes);
    /* Make an individual satisfy the problem's rules (default: none); runs after clamping. */
    void (*repair)(void *ctx, ms_rng *rng, double *genes);
    /* Redraw gene k for the reset mutation (default: uniform on its grid inside its bounds). */
    void (*reset_gene)(void *ctx, ms_rng *rng, double *genes, uint32_t k);
    /* Gauss mutation of gene k (default: gene + N(0, (hi - lo) / 10)); clamping and grid follow. */
    void (*gauss_gene)(void *ctx, ms_rng *rng, double *genes, uint32_t k);
    /* Fitness of one individual; seed = its private stream.  Non-zero return = fatal error. */
    int (*eval)(void *ctx, const double *genes, uint64_t seed, ms_ga_eval *out);
    const uint32_t *cut_points; /* allowed cuts c (cut between genes c-1 and c), 1..n-1; NULL = all */
    uint32_t n_cut_points;
    uint32_t station_stride;    /* single station swaps k and k+stride, k < stride; 0 = n_genes/2 */
    void *ctx;
} ms_ga_problem;

/* Evaluates n individuals (genes row-major, n_genes each); out[i] by index.
 * The default (ctx NULL in ms_ga_init) calls problem->eval serially;
 * ms_ga_pool.h provides a threaded one. */
typedef int (*ms_ga_batch_fn)(void *batch_ctx, const ms_ga_problem *p, const double *genes,
                              uint32_t n, const uint64_t *seeds, ms_ga_eval *out);

typedef struct {
    double best;                /* fitness of slot 0 after the generation */
    double best_violation;
    double average;             /* mean fitness (NaNs excluded) */
    uint64_t evaluations;       /* cumulative */
} ms_ga_gen_stats;

/* Run state: plain data (a checkpoint stores it); fields are read-only for callers. */
typedef struct {
    ms_ga_settings set;
    ms_ga_problem prob;
    ms_ga_batch_fn batch;
    void *batch_ctx;
    ms_rng rng;                 /* the GA's own stream */
    uint32_t generation;        /* 0 after ms_ga_start */
    uint64_t evaluations;
    uint32_t last_improvement;  /* generation of the last strict improvement of the best */
    ms_ga_eval best_ever;       /* best result seen (equals slot 0 when n_elite >= 1) */
    ms_ga_termination term;
    bool started;
    /* caller memory, carved by ms_ga_init */
    double *genes;              /* P x n_genes, ranked (slot 0 best) */
    ms_ga_eval *res;            /* P */
    double *next_genes;         /* P x n_genes scratch */
    ms_ga_eval *next_res;       /* P */
    uint64_t *seeds;            /* P */
    uint32_t *order;            /* P */
    uint32_t *sel;              /* P */
    double *weight;             /* P */
    ms_ga_gen_stats *hist;      /* max_gen + 1 entries: stats of generations 0..generation */
} ms_ga;

/* Bytes of caller memory a run with these settings and problem needs. */
size_t ms_ga_mem_size(const ms_ga_settings *s, const ms_ga_problem *p);

/* Check settings against the problem; on error *field names the bad setting (static string). */
ms_ga_status ms_ga_check(const ms_ga_settings *s, const ms_ga_problem *p, const char **field);

/* Bind settings, problem, evaluator (batch NULL = serial) and memory (8-byte aligned). */
ms_ga_status ms_ga_init(ms_ga *ga, const ms_ga_settings *s, const ms_ga_problem *p,
                        ms_ga_batch_fn batch, void *batch_ctx, void *mem, size_t mem_size);

/* Seed the stream, create, evaluate and rank generation 0 (P evaluations). */
ms_ga_status ms_ga_start(ms_ga *ga);

/* One generation; *term receives the termination reason (MS_GA_RUNNING = go on). */
ms_ga_status ms_ga_step(ms_ga *ga, ms_ga_termination *term);

/* Recompute the termination reason from the current state (e.g. after a resume). */
ms_ga_termination ms_ga_check_termination(const ms_ga *ga);

/* The ranking order: < 0 when a ranks before b (feasible first, then by
 * violation, then higher fitness), 0 when equal, > 0 after. */
int ms_ga_eval_cmp(const ms_ga_eval *a, const ms_ga_eval *b);

/* Genes of the individual at rank `slot` (0 = best). */
static inline const double *ms_ga_genes(const ms_ga *ga, uint32_t slot)
{
    return ga->genes + (size_t)slot * ga->prob.n_genes;
}

/* The generic serial evaluator (problem->eval for each individual in order). */
int ms_ga_batch_serial(void *batch_ctx, const ms_ga_problem *p, const double *genes, uint32_t n,
                       const uint64_t *seeds, ms_ga_eval *out);

/* Settings of the thesis's basic GA (P 20, fittest half, random, single point, reset, rate 1,
 * 1 elite, 100 generations, 50 stall, average >= -0.1, best >= 0). */
void ms_ga_settings_default(ms_ga_settings *s);

/* Operator and termination names ("fittest-half", "roulette", ...), and the reverse look-up.
 * Parsers return false for an unknown name. */
const char *ms_ga_selection_name(ms_ga_selection v);
const char *ms_ga_pairing_name(ms_ga_pairing v);
const char *ms_ga_mating_name(ms_ga_mating v);
const char *ms_ga_mutation_name(ms_ga_mutation v);
const char *ms_ga_termination_name(ms_ga_termination v);
const char *ms_ga_status_name(ms_ga_status v);
bool ms_ga_selection_parse(const char *name, ms_ga_selection *v);
bool ms_ga_pairing_parse(const char *name, ms_ga_pairing *v);
bool ms_ga_mating_parse(const char *name, ms_ga_mating *v);
bool ms_ga_mutation_parse(const char *name, ms_ga_mutation *v);
bool ms_ga_termination_parse(const char *name, ms_ga_termination *v);

/* Comma-separated list of the allowed names, for error messages and --help. */
const char *ms_ga_selection_names(void);
const char *ms_ga_pairing_names(void);
const char *ms_ga_mating_names(void);
const char *ms_ga_mutation_names(void);

/* The generation's operators on their own (NSGA-II, ms_nsga2.h, breeds with them), each drawing
 * from rng: mate two children in place by s->mating (s->sbx_eta); mutate g by s->mutation
 * (s->mutation_rate, s->pm_eta, the problem's reset/gauss hooks); snap every gene to its grid and
 * bounds, run the problem's repair and snap again.  ms_ga_step uses exactly these. */
void ms_ga_mate(const ms_ga_settings *s, const ms_ga_problem *p, ms_rng *rng, double *c1, double *c2);
void ms_ga_mutate(const ms_ga_settings *s, const ms_ga_problem *p, ms_rng *rng, double *g);
void ms_ga_snap_repair(const ms_ga_problem *p, ms_rng *rng, double *g);

/* Helpers for problem hooks: value x snapped to gene k's grid and clamped to its bounds;
 * a uniform grid point inside [a, b] (a <= b, on gene k's grid). */
double ms_ga_snap(const ms_ga_problem *p, uint32_t k, double x);
double ms_ga_uniform_grid(const ms_ga_problem *p, uint32_t k, ms_rng *rng, double a, double b);

#endif
