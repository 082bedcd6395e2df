/* ms_dlc_search.h - the lane-change search of `steeropt dlc` for one configuration, bounded by a
 * budget of lane changes, serial and deterministic (METHOD.md 5; docs/optimiser.md).
 *
 * The same two stages as `steeropt dlc`: the thesis's lane-change GA on d (sim/ms_prob_dlc.h;
 * settings METHOD.md 5: P 20, fittest half, random pairing, single point, reset, stop at a clean
 * pass, the stall or the generation limit), then, when it ends without a clean pass (with
 * d->margin_mm to spare), the bounded Nelder-Mead refinement from its best
 * (ms_prob_dlc_polish).  The budget is shared: the GA's generation limit is cut so that it
 * spends at most a quarter of it (MS_DLC_SEARCH_GA_SHARE; the refinement is what reaches the
 * pass: the GA's best is a start, docs/optimiser.md), the refinement gets what is left.  Every
 * lane change is serial on the caller's thread, so searches of different configurations can
 * run in parallel and each gives the same result on any machine.  A pass is decided on the final
 * individual replayed exactly as it is saved and reported (ms_prob_dlc_replay: its genes printed with
 * 2 decimals from the GA, 6 after the refinement, and read back, over the whole run): a GA pass whose
 * replay is no pass goes on to the refinement; the refinement stops only at a point whose replay
 * passes.  The replay of a GA pass is not one of `evaluations` (it is the run a report shows), but
 * when it fails the refinement's share is one lane change less, so the lane changes simulated stay
 * within the budget.
 */
#ifndef MS_DLC_SEARCH_H
#define MS_DLC_SEARCH_H

#include <stdbool.h>
#include <stdint.h>

#include "ms_ga.h"
#include "ms_prob_dlc.h"

#define MS_DLC_SEARCH_GA_SHARE 4u        /* the GA spends at most budget / 4 */
#define MS_DLC_SEARCH_MIN_BUDGET 200u    /* a quarter of it is the GA's generation 0 and two more */

typedef struct {
    double genes[MS_DLC_GENES_MAX];   /* the final individual (d's layout), as saved */
    double cost_mm;                   /* its replay's course cost */
    bool passed;                      /* its replay is a clean pass: cost exactly 0 and min clearance >= d->margin_mm */
    double ga_cost_mm;                /* the GA's best */
    uint32_t ga_generations;
    uint32_t ga_evaluations;
    ms_ga_termination ga_term;
    bool refined;                     /* the refinement ran */
    uint32_t polish_evaluations;
    uint32_t evaluations;             /* GA + refinement (<= budget) */
} ms_dlc_search_result;

/* The thesis's lane-change GA settings (METHOD.md 5) with this seed. */
void ms_dlc_search_settings(ms_ga_settings *s, uint64_t seed);

/* Search d's lane change with GA settings s (their max_gen cut to the budget's GA share) and at
 * most budget lane changes (>= MS_DLC_SEARCH_MIN_BUDGET); 0, or -1 when the settings do not fit
 * d, memory is short or budget is below the minimum. */
int ms_dlc_search(const ms_prob_dlc *d, const ms_ga_settings *s, uint32_t budget, ms_dlc_search_result *out);

#endif
