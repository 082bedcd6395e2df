/* ms_prob_calib.h - calibrating the reference vehicle to METHOD.md 1.1.
 *
 * The thesis publishes four figures of the original configuration in the
 * 10 km/h steady turn: curb-to-curb radius 7432.84 mm, maximum slip 4.6 deg,
 * lateral acceleration 0.202 g (read as the body-fixed accelerometer value,
 * REFERENCE-VEHICLE.md) and roll 3.658 deg.  The unknown parameters fitted:
 *
 *   track_m (all axles)        [2.30, 2.50] m   the curb point's lateral offset: the radius
 *   axle_x_scale               [0.90, 1.10]     all axle positions x_i scaled about the CoG:
 *                                               the turn centre and the curb point's
 *                                               longitudinal offset, so the ratio of the
 *                                               CoG radius (lateral acceleration) to the
 *                                               curb radius
 *   tire.lky                   [0.70, 1.30]     cornering-stiffness scale: the slip angles
 *   cog_height_m               [1.10, 1.60] m   roll moment and load transfer
 *   roll_stiffness_nm_per_rad  [4e5, 1.2e6]     roll angle, hence g sin(roll) in the
 *                                               body-fixed lateral acceleration
 *
 * Each has a dominant effect on one figure (the radius has two, through the
 * curb point's two offsets); everything else keeps its documented estimate
 * (docs/model.md).
 * Fitness = -sum_i ((figure_i - target_i) / scale_i)^2 with scales 1 mm,
 * 0.01 deg, 0.001 g, 0.01 deg (the published figures' last digit).
 */
#ifndef MS_PROB_CALIB_H
#define MS_PROB_CALIB_H

#include "ms_ga.h"
#include "ms_turn.h"
#include "ms_vehicle.h"

#define MS_CALIB_GENES 5
#define MS_CALIB_FIGURES 4

typedef struct {
    ms_vehicle_params base;       /* the vehicle whose unknowns are fitted */
    ms_turn_opts opts;
    double lo[MS_CALIB_GENES], hi[MS_CALIB_GENES];
} ms_prob_calib;

/* Published targets (radius mm, max slip deg, body-fixed lateral acceleration g, roll deg). */
extern const double ms_calib_target[MS_CALIB_FIGURES];
/* Scales of the residuals (same units). */
extern const double ms_calib_scale[MS_CALIB_FIGURES];

/* Static names of the fitted parameters and of the figures. */
const char *ms_calib_gene_name(unsigned k);
const char *ms_calib_figure_name(unsigned i);

/* Set up from a base vehicle with 4 axles; false otherwise. */
bool ms_prob_calib_init(ms_prob_calib *c, const ms_vehicle_params *base, const ms_turn_opts *o);

/* Fill the GA problem (continuous genes inside the bounds). */
void ms_prob_calib_problem(ms_prob_calib *c, ms_ga_problem *p);

/* The base vehicle with the genes applied. */
void ms_prob_calib_apply(const ms_prob_calib *c, const double *genes, ms_vehicle_params *out);

/* The base vehicle's current values of the fitted parameters. */
void ms_prob_calib_current(const ms_prob_calib *c, double *genes);

/* Run the original configuration on the vehicle with these genes: figures[4] and the fitness. */
ms_turn_status ms_prob_calib_figures(const ms_prob_calib *c, const double *genes, double *figures,
                                     double *fitness);

/* Bounded Nelder-Mead polish from start (max_evals turn runs); best in out, returns its fitness. */
double ms_prob_calib_polish(const ms_prob_calib *c, const double *start, unsigned max_evals, double *out);

#endif
