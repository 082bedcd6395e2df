/* ms_prob_axles.h - the axle-position study as a GA problem (`steeropt axles`,
 * docs/optimiser.md "Axle positions").
 *
 * Genes: the 8 maximum angles of the turn problem (ms_prob_turn.h: same
 * bounds, grid, rules and hooks), unless they are fixed, then the
 * longitudinal position x_m of each of the 4 axles (ISO 8855, from the CoG,
 * + ahead, as the vehicle file's [axleN] x_m) on a 1 mm grid.  Fitness: the
 * turn problem's eq. 4.10 (J with b1) in the 10 km/h steady turn of the
 * vehicle with that layout.
 *
 * Bounds (all in whole millimetres, rounded inward):
 *   - no wheel beyond a hull end less an overhang: axle 1 at most
 *     body_front_m - overhang_front_m - R ahead of the CoG, axle 4 at least
 *     body_rear_m - overhang_rear_m - R behind it (R = the tire's unloaded radius);
 *   - adjacent axles at least s = 2 R + wheel_gap_m apart, order kept (axle 1 frontmost);
 *   - the CoG between the first and the last axle (the model's rule): axle 1 at
 *     least 1 mm ahead of it, axle 4 at least 1 mm behind it.
 * So axle k (0-based) lies in [rear + (3 - k) s, front - k s].  Repair (after
 * every operator, deterministic, one pass each way): positions sorted front to
 * rear, each clamped to its axle's bounds, then each pushed back to s behind its
 * front neighbour; that pass never leaves the bounds.
 *
 * What follows the layout: the vehicle of an individual is the base vehicle with
 * these x_m (static axle loads and the load-transfer coefficients, the turning
 * centre and Ackermann geometry of the steering configuration built from it by
 * sim/ms_steercfg, the course length of the lane change) and its yaw inertia
 * moved by the parallel-axis terms of the unsprung masses (and of the sprung
 * mass, placed so that the whole vehicle's CoG stays at the origin); the
 * reference layout gives the base vehicle unchanged (bit for bit).  A layout the
 * model refuses (e.g. an axle that would carry no sprung load) is infeasible
 * (violation 1, fitness -1e9), as is a turn that fails.
 *
 * The lane-change constraint (optional, ms_prob_axles_set_dlc_check): every layout whose turn
 * is feasible is also driven through the double lane change by one fixed open-loop function
 * (steeropt axles: the one tuned on the reference layout); a layout that does not pass with it
 * is infeasible, violation = its course cost in metres (10 when the lane change ends in a model
 * error).  A sufficient condition, not a necessary one: a layout that fails with that input may
 * pass with a function tuned for it.
 */
#ifndef MS_PROB_AXLES_H
#define MS_PROB_AXLES_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "ms_dlc.h"
#include "ms_ga.h"
#include "ms_lanefn.h"
#include "ms_prob_turn.h"
#include "ms_turn.h"
#include "ms_vehicle.h"

#define MS_AXLES_N 4u
#define MS_AXLES_MAX_GENES (MS_TURN_GENES + MS_AXLES_N)
#define MS_AXLES_GRID_M 0.001

/* Documented defaults of the bounds (docs/optimiser.md). */
#define MS_AXLES_DEFAULT_OVERHANG_M 0.5
#define MS_AXLES_DEFAULT_WHEEL_GAP_M 0.2

typedef struct {
    double overhang_front_m;   /* hull front ahead of axle 1's tire, [0, 10] */
    double overhang_rear_m;    /* hull rear behind axle 4's tire, [0, 10] */
    double wheel_gap_m;        /* tire to tire between adjacent axles, [0, 10] */
} ms_axles_bounds;

typedef struct {
    ms_prob_turn t;            /* the turn problem (angle genes, fitness) on the base vehicle */
    ms_ga_problem turn_p;      /* its hooks */
    const ms_vehicle_params *base;
    bool fixed_angles;
    int32_t angles_mdeg[MS_TURN_GENES];   /* the fixed angles (thesis signs) when fixed_angles */
    unsigned n_genes;          /* 4, or 12 with the angles */
    unsigned pos0;             /* index of axle 1's gene (0 or 8) */
    ms_axles_bounds b;
    int64_t front_mm, rear_mm, spacing_mm;   /* wheel-centre limits and the minimum spacing */
    int64_t lo_mm[MS_AXLES_N], hi_mm[MS_AXLES_N];
    double lo[MS_AXLES_MAX_GENES], hi[MS_AXLES_MAX_GENES], grid[MS_AXLES_MAX_GENES];
    uint32_t cuts[5];
    uint32_t n_cuts;
    bool dlc_check;            /* the lane-change constraint */
    ms_lane_params dlc_lp;
    ms_dlc_opts dlc_opts;
} ms_prob_axles;

/* Set up the problem on vehicle vp (4 axles) with turn options o, bias b1 in [0, 1], the
 * angles fixed to fixed_mdeg (thesis-sign mdeg, L1..R4) or optimised (NULL), and bounds bo.
 * 0, or -1 with a message naming the field, the value and what is allowed in err. */
int ms_prob_axles_init(ms_prob_axles *x, const ms_vehicle_params *vp, const ms_turn_opts *o, double b1,
                       const int32_t *fixed_mdeg, const ms_axles_bounds *bo, char *err, size_t errlen);

/* Add the lane-change constraint: the lane change of options o driven by lp. */
void ms_prob_axles_set_dlc_check(ms_prob_axles *x, const ms_lane_params *lp, const ms_dlc_opts *o);

/* Fill the GA problem description (hooks bound to x). */
void ms_prob_axles_problem(ms_prob_axles *x, ms_ga_problem *p);

/* Static gene names: "L1".."R4" then "x1_m".."x4_m" (angles optimised), or only the latter. */
const char *ms_axles_gene_name_angles(unsigned k);
const char *ms_axles_gene_name_fixed(unsigned k);

/* The 4 positions (m) and the 8 angles (thesis mdeg) of an individual. */
void ms_prob_axles_positions(const ms_prob_axles *x, const double *genes, double pos_m[MS_AXLES_N]);
void ms_prob_axles_mdeg(const ms_prob_axles *x, const double *genes, int32_t mdeg[MS_TURN_GENES]);

/* Genes from positions (m) and angles (deg, thesis signs; ignored when the angles are fixed). */
void ms_prob_axles_genes(const ms_prob_axles *x, const double pos_m[MS_AXLES_N], const double *angles_deg,
                         double *genes);

/* The repair of the positions (m) in place (see above). */
void ms_prob_axles_repair_positions(const ms_prob_axles *x, double pos_m[MS_AXLES_N]);

/* The range (m) axle k may take with the other positions held: its bounds, and s from its neighbours
 * (whole millimetres, the neighbours' positions rounded to them). */
void ms_prob_axles_range(const ms_prob_axles *x, const double pos_m[MS_AXLES_N], unsigned k, double *lo_m,
                         double *hi_m);

/* The base vehicle with these positions (and the yaw inertia that follows them) into *out. */
void ms_prob_axles_vehicle(const ms_prob_axles *x, const double pos_m[MS_AXLES_N], ms_vehicle_params *out);

/* Run the turn of an individual (trace may be NULL): MS_TURN_E_MODEL when the model refuses the layout. */
ms_turn_status ms_prob_axles_simulate(const ms_prob_axles *x, const double *genes, ms_trace *trace,
                                      ms_turn_result *res);

#endif
