/* ms_prob_dlc.h - the lane-change study as a GA problem (METHOD.md 5).
 *
 * Default (METHOD.md 5 as corrected): 8 genes on a 0.01 grid, order b1, a1,
 * c1, d1, a2, b2, c2, d2, with b1 = U(b1_lo, b1_hi) in a range around the time
 * the CoG reaches the course (ms_prob_dlc_b1_range).  The thesis's setting, b1
 * = 3.25 s fixed (7 genes, order a1, c1, d1, a2, b2, c2, d2), stays available
 * (ms_prob_dlc_init).  The thesis's construction rule draws each
 * gene relative to its predecessor: a1 = U(3, 4.2), c1 = a1 + U(0, 1),
 * d1 = b1 + U(0.15, 0.95), a2 = U(3, 4.2), b2 = d1 + U(1.25, 1.75),
 * c2 = a2 + U(0, 1), d2 = b2 + U(0.4, 1.0).  Reset mutation redraws a gene by
 * the same rule from the individual's current predecessor.  The genes' bounds
 * are the union of what the rule can produce (a1 [3, 4.2], c1 [3, 5.2], d1
 * [3.4, 4.2], ...); crossover may combine genes outside the rule's relative
 * ranges, which the thesis also allowed.  Fitness = -cost (mm): 0 = a clean pass.
 *
 * Beyond the thesis (docs/optimiser.md, lane-change study), off by default:
 * other construction ranges (ms_dlc_ranges; ms_dlc_ranges_wide() is the
 * documented "wide" set).  Relative rules stay relative: d1 = b1 + U(...) uses
 * the individual's own b1 when it is a gene.
 */
#ifndef MS_PROB_DLC_H
#define MS_PROB_DLC_H

#include <stdbool.h>
#include <stdint.h>

#include "ms_dlc.h"
#include "ms_ga.h"
#include "ms_vehicle.h"

#define MS_DLC_GENES 7     /* the thesis's gene count (b1 fixed) */
#define MS_DLC_GENES_MAX 8 /* with a free b1 */

/* The free b1's default range around the course entry t_e (the time the CoG reaches the course
 * start at constant speed): [t_e - 0.5 s, t_e + 1.5 s].  The first bump of eq. 5.1 is at half
 * height 0.55 s either side of b1 (atanh 0.5) and gone 1.5 s away from it; the CoG crosses the
 * 15 m entry lane in 0.68 s and the first transition in 1.3 s at 80 km/h.  So the range spans a
 * first lane change that begins before the vehicle enters the course to one that peaks as the CoG
 * is half-way through the transition; the thesis's 3.25 s (t_e + 1.36 s on our course) is inside.
 * At 80 km/h and 42 m: 1.39 .. 3.39 s. */
#define MS_DLC_B1_BEFORE_ENTRY_S 0.5
#define MS_DLC_B1_AFTER_ENTRY_S 1.5

/* The default free-b1 range for these options (course entry from ms_dlc_course_entry_time_s), rounded
 * inward to the 0.01 grid and kept inside [0.5, 10] s. */
void ms_prob_dlc_b1_range(const ms_dlc_opts *o, double *b1_lo, double *b1_hi);

/* Construction ranges (deg, s): a = U(a_min, a_max), c = a + U(c_extra_min, c_extra_max),
 * d1 = b1 + U(d1_gap_min, d1_gap_max), b2 = d1 + U(b2_gap_...), d2 = b2 + U(d2_gap_...). */
typedef struct {
    double a_min, a_max, c_extra_min, c_extra_max;
    double d1_gap_min, d1_gap_max, b2_gap_min, b2_gap_max, d2_gap_min, d2_gap_max;
} ms_dlc_ranges;

/* The thesis's ranges (METHOD.md 5, the MS_LANE_* constants). */
ms_dlc_ranges ms_dlc_ranges_thesis(void);

/* The "wide" ranges: a U(1.5, 8), c - a U(-1, 2), d1 - b1 U(0.15, 1.5), b2 - d1 U(0.5, 2.5),
 * d2 - b2 U(0.2, 1.5) (docs/optimiser.md gives the reasons). */
ms_dlc_ranges ms_dlc_ranges_wide(void);

typedef struct {
    const ms_vehicle_params *vp;
    ms_dlc_opts opts;
    int32_t angles_mdeg[2 * MS_MAX_AXLES]; /* thesis-sign maximum angles L1..Ln, R1..Rn (n = vp->n_axles;
                                             the rest 0) */
    double b1;                    /* the fixed first-peak time (s); unused when free_b1 */
    bool free_b1;                 /* b1 is gene 0, U(b1_lo, b1_hi) */
    double b1_lo, b1_hi;
    ms_dlc_ranges r;
    unsigned n_genes;             /* MS_DLC_GENES, or MS_DLC_GENES_MAX with free_b1 */
    double margin_mm;             /* the polish's pass also needs this clearance (mm, >= 0; 0 after init) */
    double lo[MS_DLC_GENES_MAX], hi[MS_DLC_GENES_MAX], grid[MS_DLC_GENES_MAX];
    bool seeded;                  /* the first population around start (ms_prob_dlc_seed) */
    double start[MS_DLC_GENES_MAX];
    double spread[MS_DLC_GENES_MAX];
    unsigned n_init_;             /* individuals drawn so far (private to ms_prob_dlc.c) */
} ms_prob_dlc;

/* Static gene names of the thesis's 7 genes "a1", "c1", "d1", "a2", "b2", "c2", "d2". */
const char *ms_dlc_gene_name(unsigned k);

/* Static gene names with a free b1 (the default): "b1", "a1", "c1", "d1", "a2", "b2", "c2", "d2". */
const char *ms_dlc_gene_name_free_b1(unsigned k);

/* Set up the problem with a fixed b1 (s; the thesis's setting is 3.25, 7 genes; the relative gene rules
 * follow it) for these maximum angles (2 * vp->n_axles values L1..Ln, R1..Rn; NULL =
 * ms_dlc_default_angles_mdeg, for 4 axles only); false if vp has fewer than 2 or more than MS_MAX_AXLES
 * axles, angles is NULL on a vehicle without 4 axles, or b1 is outside [0.5, 10].  The default study (b1 free) is ms_prob_dlc_init_ex with free_b1 and
 * ms_prob_dlc_b1_range. */
bool ms_prob_dlc_init(ms_prob_dlc *d, const ms_vehicle_params *vp, const ms_dlc_opts *o,
                      const int32_t *angles_mdeg, double b1);

/* As ms_prob_dlc_init, then b1 free in [b1_lo, b1_hi] (when free_b1) and these construction ranges
 * (NULL = the thesis's); false also if b1_lo/b1_hi are outside [0.5, 10] or reversed, or a range is
 * reversed, non-finite, an amplitude outside [0, 20] or a gap negative. */
bool ms_prob_dlc_init_ex(ms_prob_dlc *d, const ms_vehicle_params *vp, const ms_dlc_opts *o,
                         const int32_t *angles_mdeg, double b1, bool free_b1, double b1_lo, double b1_hi,
                         const ms_dlc_ranges *ranges);

/* Seed the GA's first population around the eq. 5.1 parameters lp (steeropt dlc --start-from-model):
 * the first individual is lp on the 0.01 grid, every other one lp + U(-s, s) per gene (s = 0.3 deg for
 * the amplitudes, 0.15 s for the times) on the grid; each gene's bounds are widened to hold lp +- s (the
 * estimate may lie outside the thesis's ranges), the times kept in order (b1 <= d1 <= b2 <= d2).  The
 * reset mutation keeps the construction rule.  false (d unchanged) if lp is invalid or b1 is fixed and
 * differs from lp's. */
bool ms_prob_dlc_seed(ms_prob_dlc *d, const ms_lane_params *lp);

/* Fill the GA problem description (hooks bound to d). */
void ms_prob_dlc_problem(ms_prob_dlc *d, ms_ga_problem *p);

/* Genes to the eq. 5.1 parameters (b1 = d->b1 unless free). */
void ms_prob_dlc_params(const ms_prob_dlc *d, const double *genes, ms_lane_params *lp);

/* Run the lane change for these genes (trace may be NULL); returns the status. */
ms_dlc_status ms_prob_dlc_simulate(const ms_prob_dlc *d, const double *genes, ms_trace *trace,
                                   ms_dlc_result *res);

/* steeropt dlc's default budget of the refinement after a GA that ends without a clean pass. */
#define MS_DLC_POLISH_DEFAULT 5000u

/* Decimals of the genes as every report prints and saves them: the GA's 0.01 grid, the refinement's
 * 1e-6 (best_params.txt, polished_params.txt, a front point's dlc_params.txt, strategies.csv). */
#define MS_DLC_GRID_DECIMALS 2
#define MS_DLC_POLISH_DECIMALS 6

/* A final individual replayed exactly as it is saved and reported: what decides a pass. */
typedef struct {
    double genes[MS_DLC_GENES_MAX];   /* the genes as saved (printed with their decimals, read back) */
    ms_dlc_status status;             /* of the replay */
    ms_dlc_result res;                /* the whole lane change of those genes (steersim dlc --params) */
    bool passed;                      /* status ok, res.passed (cost exactly 0, the course completed) and
                                         a min clearance >= d->margin_mm */
} ms_dlc_replay;

/* genes (d->n_genes) as a file holding them with `decimals` (0..9) decimals reads them back: each
 * printed with %.*f and read with strtod, so a replay from the printed text is bit-identical. */
void ms_prob_dlc_saved_genes(const ms_prob_dlc *d, const double *genes, int decimals, double *saved);

/* Replay genes as saved with `decimals` decimals over the whole run (d's options with
 * stop_after_course off, as `steersim dlc --angles ... --params ...` runs it; trace may be NULL)
 * into *out; returns out->passed. */
bool ms_prob_dlc_replay(const ms_prob_dlc *d, const double *genes, int decimals, ms_trace *trace,
                        ms_dlc_replay *out);

/* Nelder-Mead polish from start (d->n_genes genes), off the 0.01 grid: simplex steps 0.2 then 0.05
 * (deg / s) alternating over restarts from the best point, each restart at most 600 iterations,
 * genes clamped to d's bounds; minimises cost + max(0, margin_mm - min clearance) (the cost alone
 * when d->margin_mm is 0) on d's options and stops at the first point whose objective is 0 and whose
 * replay as saved (ms_prob_dlc_replay, MS_DLC_POLISH_DECIMALS) passes, or after max_evals lane
 * changes (the replays counted).  A point whose objective is 0 but whose replay is no pass takes the
 * replay's objective (> 0) and the search goes on.  The final individual's replay into *rep (its
 * genes as saved; rep->passed the verdict).  Serial and deterministic.  Returns the lane changes
 * used (>= 1; <= max_evals when max_evals >= 2: the start and the final replay are two). */
unsigned ms_prob_dlc_polish_replay(const ms_prob_dlc *d, const double *start, unsigned max_evals,
                                   ms_dlc_replay *rep);

/* ms_prob_dlc_polish_replay with the final genes (as saved) in out and the replay's course cost in
 * *cost_mm (1e12 when the replay did not complete); cost 0 is a pass only without a margin. */
unsigned ms_prob_dlc_polish(const ms_prob_dlc *d, const double *start, unsigned max_evals, double *out,
                            double *cost_mm);

/* After the lane-change GA: its best (ga_best, on the grid; ga_fitness its fitness) replayed as saved
 * (MS_DLC_GRID_DECIMALS) when the GA calls it a clean pass (fitness >= 0); when that replay is no pass
 * (with d->margin_mm) and polish_budget > 0, the refinement from it with polish_budget lane changes.
 * *rep is the final individual's replay (rep->passed the verdict), *refined whether the refinement
 * ran, the return value the refinement's lane changes (0 without it; the GA's replay is not one of
 * them).  Without a GA pass and without a refinement the GA's best is replayed too. */
unsigned ms_prob_dlc_conclude(const ms_prob_dlc *d, const double *ga_best, double ga_fitness,
                              unsigned polish_budget, ms_dlc_replay *rep, bool *refined);

#endif
