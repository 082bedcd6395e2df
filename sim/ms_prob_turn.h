/* ms_prob_turn.h - the turning-radius optimisation as a GA problem (METHOD.md 3, 4).
 *
 * 8 genes, degrees, thesis signs, order L1, L2, L3, L4, R1, R2, R3, R4, on a
 * 0.1 deg grid inside the limits of Table 4.2.  Rule: on each axle the outer
 * (right) wheel's magnitude is below the inner (left) one's: the initial
 * individual draws the inner gene first and then the outer one among the grid
 * points of smaller magnitude (the same distribution as the thesis's "redraw
 * until smaller", without an unbounded loop); repair does the same for any
 * axle an operator broke; reset redraws the chosen gene among the values that
 * keep the rule; gauss adds N(0, sigma) with sigma = the gap to the same
 * axle's other wheel and clamps to +-27 deg (the thesis code), then to the
 * gene's limits; repair follows.  Single point cuts after gene 2, 4 or 6;
 * single station swaps genes k and k+4 (one axle).
 *
 * Fitness, higher is better:
 *   MS_TURN_FIT_BIASED  (eq. 4.8-4.10, every thesis run)
 *       J = b1 (7000 - r)/1000 + b2 (3 - a_max)/2, r in mm, a_max in deg;
 *   MS_TURN_FIT_PENALTY (eq. 4.6)
 *       F = 1 / (0.92 r + 0.01 sum_i a_i), a_i = the tire's max |slip| (deg) in the
 *       window if below 3 deg, else 1e6.
 * A turn that fails (model error) is infeasible (violation 1) with fitness -1e9.
 */
#ifndef MS_PROB_TURN_H
#define MS_PROB_TURN_H

#include <stdint.h>

#include "ms_ga.h"
#include "ms_turn.h"
#include "ms_vehicle.h"

#define MS_TURN_GENES 8

typedef enum { MS_TURN_FIT_BIASED = 0, MS_TURN_FIT_PENALTY = 1 } ms_turn_fitness;

typedef struct {
    const ms_vehicle_params *vp;  /* 4 axles */
    ms_turn_opts opts;
    ms_turn_fitness kind;
    double b1, b2;                /* biases, b1 + b2 = 1 */
    double lo[MS_TURN_GENES], hi[MS_TURN_GENES], grid[MS_TURN_GENES];
    uint32_t cuts[3];
} ms_prob_turn;

/* Table 4.2 limits (limit a, limit b), degrees, thesis signs. */
extern const double ms_turn_gene_limit_a[MS_TURN_GENES];
extern const double ms_turn_gene_limit_b[MS_TURN_GENES];

/* Static gene names "L1".."R4". */
const char *ms_turn_gene_name(unsigned k);

/* Set up the problem (b1 in [0, 1]; b2 = 1 - b1); false when vp has not 4 axles or b1 is out of range. */
bool ms_prob_turn_init(ms_prob_turn *t, const ms_vehicle_params *vp, const ms_turn_opts *o,
                       ms_turn_fitness kind, double b1);

/* Fill the GA problem description (hooks bound to t). */
void ms_prob_turn_problem(ms_prob_turn *t, ms_ga_problem *p);

/* Genes (deg) to thesis-sign millidegrees (rounded to 1 mdeg). */
void ms_prob_turn_mdeg(const double *genes, int32_t mdeg[MS_TURN_GENES]);

/* Run the turn for these genes (trace may be NULL); returns the turn status. */
ms_turn_status ms_prob_turn_simulate(const ms_prob_turn *t, const double *genes, ms_trace *trace,
                                     ms_turn_result *res);

/* eq. 4.10 for a result (figures of a successful turn). */
double ms_prob_turn_biased(double b1, double radius_mm, double max_slip_deg);

#endif
