/* ms_prob_front.h - the radius/slip trade-off front as an NSGA-II problem (METHOD.md 3, 4, 6).
 *
 * The genes, limits, grid and rules of the turning study (ms_prob_turn.h: L1..L4, R1..R4,
 * thesis signs, Table 4.2, 0.1 deg, outer below inner on every axle; its init, repair, reset
 * and gauss hooks, single point after gene 2, 4 or 6, single station k / k + 4), and two
 * objectives, both minimised, from the full steady turn of METHOD.md 3: objective 0 the
 * curb-to-curb radius (mm, three-point), objective 1 the maximum tire slip (deg).  No bias:
 * the front is the answer for every b1 at once (each b1 of eq. 4.10 picks one of its points).
 * A turn that fails is infeasible (violation 1, objectives +inf), as in the turning study.
 */
#ifndef MS_PROB_FRONT_H
#define MS_PROB_FRONT_H

#include "ms_nsga2.h"
#include "ms_prob_turn.h"

#define MS_FRONT_OBJ_RADIUS 0u
#define MS_FRONT_OBJ_SLIP 1u

typedef struct {
    ms_prob_turn t;               /* genes, rules and the turn (its bias unused) */
    ms_ga_problem base;           /* t's GA problem: genes and hooks */
} ms_prob_front;

/* Set up for this 4-axle vehicle and turn (f must not move afterwards: its hooks point into it);
 * false when vp has not 4 axles. */
bool ms_prob_front_init(ms_prob_front *f, const ms_vehicle_params *vp, const ms_turn_opts *o);

/* Fill the NSGA-II problem (bound to f; f must outlive it). */
void ms_prob_front_problem(ms_prob_front *f, ms_nsga2_problem *p);

#endif
