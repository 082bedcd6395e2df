/* ms_prob_dlc.h - the lane-change study as a GA problem (METHOD.md 5).
 *
 * 7 genes on a 0.01 grid, order a1, c1, d1, a2, b2, c2, d2 (b1 = 3.25 s
 * fixed).  The thesis's construction rule draws each gene relative to its
 * predecessor: a1 = U(3, 4.2), c1 = a1 + U(0, 1), d1 = b1 + U(0.15, 0.95),
 * a2 = U(3, 4.2), b2 = d1 + U(1.25, 1.75), c2 = a2 + U(0, 1),
 * d2 = b2 + U(0.4, 1.0).  Reset mutation redraws a gene by the same rule from
 * the individual's current predecessor.  The genes' bounds are the union of
 * what the rule can produce (a1 [3, 4.2], c1 [3, 5.2], d1 [3.4, 4.2], ...);
 * crossover may combine genes outside the rule's relative ranges, which the
 * thesis also allowed.  Fitness = -cost (mm): 0 = a clean pass.
 */
#ifndef MS_PROB_DLC_H
#define MS_PROB_DLC_H

#include <stdint.h>

#include "ms_dlc.h"
#include "ms_ga.h"
#include "ms_vehicle.h"

#define MS_DLC_GENES 7

typedef struct {
    const ms_vehicle_params *vp;
    ms_dlc_opts opts;
    int32_t angles_mdeg[8];       /* thesis-sign maximum angles L1..L4, R1..R4 */
    double b1;                    /* the fixed first-peak time (s); MS_LANE_B1_FIXED_S unless changed */
    double lo[MS_DLC_GENES], hi[MS_DLC_GENES], grid[MS_DLC_GENES];
} ms_prob_dlc;

/* Static gene names "a1", "c1", "d1", "a2", "b2", "c2", "d2". */
const char *ms_dlc_gene_name(unsigned k);

/* Set up for these maximum angles (NULL = ms_dlc_default_angles_mdeg) and fixed b1 (s, the thesis
 * 3.25; the relative gene rules follow it); false if vp has not 4 axles or b1 is outside [0.5, 10]. */
bool ms_prob_dlc_init(ms_prob_dlc *d, const ms_vehicle_params *vp, const ms_dlc_opts *o,
                      const int32_t *angles_mdeg, double b1);

/* Fill the GA problem description (hooks bound to d). */
void ms_prob_dlc_problem(ms_prob_dlc *d, ms_ga_problem *p);

/* Genes to the eq. 5.1 parameters (b1 = d->b1). */
void ms_prob_dlc_params(const ms_prob_dlc *d, const double *genes, ms_lane_params *lp);

/* Run the lane change for these genes (trace may be NULL); returns the status. */
ms_dlc_status ms_prob_dlc_simulate(const ms_prob_dlc *d, const double *genes, ms_trace *trace,
                                   ms_dlc_result *res);

#endif
