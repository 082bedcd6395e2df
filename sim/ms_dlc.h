/* ms_dlc.h - the NATO double lane change and the single lane change (METHOD.md section 5).
 *
 * The open-loop function eq. 5.1 (ms_lanefn.h; the first bracket alone for the
 * single lane change) gives, every steer_period_us, the angle of axle 1's
 * reference (left) wheel; it goes to the steering provider as MS_DEMAND_ANGLE
 * with MS_MAP_ACKERMANN, so the steering core computes axle 1's other wheel by
 * Ackermann, axle 2 by the ratio of the maxima, and its speed-dependent
 * strategy holds the low-speed-only (rear) axles at 0 at 80 km/h.  The angles
 * are held between provider calls; the model steps every dt_s.  Speed is held
 * by the model's velocity controller at speed_mps.
 *
 * Course (ms_course.h): B = the vehicle's overall width (overall_width_m,
 * METHOD.md 5 as corrected: the standard sizes its lanes from the vehicle's
 * width), L = axle 1 to the last axle.  What must stay inside are the four
 * body-corner markers (body_front_m, body_rear_m, body_width_m), a separate
 * geometry.  lane_basis MS_DLC_BASIS_TRACK sizes the lanes from the widest
 * axle track instead, the thesis code's B: not the standard's, and on the
 * built-in 8x8 (2.30 m track, markers 2.5 m apart) it leaves 0.14 m per side
 * in the entry lane.  The vehicle starts at x = 0, y = 0, heading +x, with its
 * CoG at the origin: course_start_m is measured from the initial CoG position
 * (so the front body corners are body_front_m closer to the course start).
 *
 * Cost: every MS_DLC_COST_DT_S of simulated time (t = 0.01, 0.02, ... s, on the
 * model output at that time) the four body corners are checked against the
 * course (ms_course_cost_add); cost_mm is the sum of the violations in mm, so
 * it is proportional to 1 / MS_DLC_COST_DT_S.  fitness = -cost_mm; 0 = pass.
 *
 * Everything is caller-owned (no globals, no allocation): runs may go in
 * parallel threads, one ms_dlc_run per thread.
 */
#ifndef MS_DLC_H
#define MS_DLC_H

#include <stdbool.h>
#include <stdint.h>

#include "ms_course.h"
#include "ms_lanefn.h"
#include "ms_model.h"
#include "ms_steer.h"
#include "ms_steer_provider.h"
#include "ms_trace.h"

#define MS_DLC_COST_DT_S    0.01          /* cost sampling interval (s): scales the cost */
#define MS_DLC_DEFAULT_DT_S 0.001         /* model step (s): cost within 2 % of dt -> 0 (docs/maneuvers.md) */
#define MS_DLC_SPEED_KMH    80.0

/* The lane-change study's maximum angles (METHOD.md 5), thesis-sign millidegrees
 * L1..L4, R1..R4: fronts L1 29, R1 26.5, L2 16, R2 13.6; rears of the original
 * configuration (1.1). */
extern const int32_t ms_dlc_default_angles_mdeg[8];

typedef enum {
    MS_DLC_BASIS_WIDTH = 0,      /* B = overall_width_m (METHOD.md 5, AVTP 03-160; default) */
    MS_DLC_BASIS_TRACK = 1       /* B = widest axle track (the thesis code's; not the standard's) */
} ms_dlc_lane_basis;

typedef struct {
    ms_model_kind model;
    ms_dlc_lane_basis lane_basis;/* what B is; default MS_DLC_BASIS_WIDTH */
    bool single;                 /* true: single lane change (first bracket, 3-section course) */
    double speed_mps;            /* target speed; default 80 km/h */
    double duration_s;           /* default 20 */
    double course_start_m;       /* course start ahead of the initial CoG; default 42 */
    double dt_s;                 /* model step; must divide MS_DLC_COST_DT_S; default MS_DLC_DEFAULT_DT_S */
    uint32_t steer_period_us;    /* provider period; default 10000 */
    bool stop_after_course;      /* stop once every corner is past the course end (GA); default false */
    const ms_steer_params *steer_params; /* the in-process core's (ms_dlc_run_local): its steering strategy,
                                            speed limit, timeouts; NULL (default) = ms_steer_params_default */
} ms_dlc_opts;

typedef enum {
    MS_DLC_OK = 0,
    MS_DLC_E_OPTS,               /* an option out of range (field names it) */
    MS_DLC_E_PARAMS,             /* eq. 5.1 parameters invalid (field names it, rule says why) */
    MS_DLC_E_COURSE,             /* the vehicle's track / axle span give no course */
    MS_DLC_E_CONFIG,             /* the steering configuration is invalid (cfg_res says why) */
    MS_DLC_E_MODEL,              /* the model refused params or an input (model_err says why) */
    MS_DLC_E_PROVIDER            /* the steering provider returned an error */
} ms_dlc_status;

typedef struct {
    ms_dlc_status status;
    const char *field;           /* option / parameter at fault (static string) */
    const char *rule;            /* for MS_DLC_E_PARAMS / _OPTS / _COURSE: the allowed range (static) */
    ms_vehicle_error model_err;
    ms_cfg_result cfg_res;
    int provider_rc;
    /* Figures.  After a model or provider error mid-run they cover the part
     * simulated (simulated_s) and passed is false. */
    ms_course course;
    ms_course_cost cost;         /* cost.cost_mm is the cost */
    double cost_mm;              /* = cost.cost_mm; fitness = -cost_mm */
    bool passed;                 /* cost 0 and the run completed */
    double max_steer_pct;        /* max |front-left angle / its maximum|, % */
    double min_speed_kmh, max_speed_kmh;
    double max_throttle_pct, max_brake_pct;
    double max_lat_acc_g;        /* max |lateral acceleration| at the CoG, horizontal frame */
    double max_lat_acc_body_g;   /* the same, body-fixed accelerometer */
    double max_yaw_rate_dps;     /* max |yaw rate| */
    double max_roll_deg;         /* max |roll| */
    double min_fz_n;             /* min tire normal force; 0 = lift-off */
    int min_fz_wheel;            /* ms_wheel_index of it */
    double max_slip_deg;         /* max |slip angle| over all tires */
    int max_slip_wheel;
    bool lift_off;               /* some wheel left the ground (Fz = 0) */
    uint16_t lifted_mask;        /* union of ms_vehicle_out.lifted */
    int lift_off_wheel;          /* ms_wheel_index of the first wheel to lift (-1: none) */
    double lift_off_t_s;         /* when it lifted (valid when lift_off) */
    double lift_off_total_s;     /* summed airborne time of all wheels */
    int max_lifted_wheels;       /* most wheels off the ground at once (n_axles = a whole side: tip-up) */
    uint16_t on_stop_mask;       /* union of ms_vehicle_out.on_stop: wheels whose suspension met a stop */
    double min_clearance_t_s;    /* when cost.min_clearance_mm occurred (valid when cost.have_clearance) */
    double course_entry_t_s;     /* when the CoG reached the course start (-1: never) */
    double max_front_steer_deg[2];   /* max |commanded angle| of axle 1 L, R (from the core) */
    double max_rear_steer_deg;   /* max |commanded angle| of the low-speed-only axles (0 expected) */
    double min_rear_authority;   /* core's rear authority, min and max over the run */
    double max_rear_authority;
    uint32_t core_status;        /* OR of the provider's status bits (MS_ST_*) over the run */
    long core_safe_steps;        /* provider calls that answered in the safe state */
    double final_y_m, final_yaw_deg; /* CoG at the end: back on the centre line? */
    double simulated_s;
    uint8_t n_axles;
} ms_dlc_result;

/* Defaults above (nonlinear model, double lane change, 80 km/h, 20 s, 42 m, ...). */
void ms_dlc_opts_default(ms_dlc_opts *o);

/* Static name of a lane basis ("width", "track"). */
const char *ms_dlc_lane_basis_name(ms_dlc_lane_basis b);

/* Time (s) at which the CoG, starting at x = 0 at o->speed_mps on a straight line, reaches the course start. */
double ms_dlc_course_entry_time_s(const ms_dlc_opts *o);

/* Course for this vehicle (B per o->lane_basis, L = axle 1 to last axle); MS_COURSE_OK or the failure. */
ms_course_status ms_dlc_course(const ms_vehicle_params *vp, const ms_dlc_opts *o, ms_course *c);

/* Run the maneuver with steering from provider(ctx); cfg is the configuration the
 * provider steers with (for the steering percentage); trace may be NULL.  Returns res->status. */
ms_dlc_status ms_dlc_run(const ms_vehicle_params *vp, const ms_dlc_opts *o, const ms_lane_params *lp,
                         const ms_steer_cfg *cfg, ms_steer_provider provider, void *ctx, ms_trace *trace,
                         ms_dlc_result *res);

/* Convenience for the GA: configuration from the thesis-sign maximum angles (L1..Ln, R1..Rn mdeg;
 * NULL = ms_dlc_default_angles_mdeg), an in-process steering core, the run.  Thread-safe. */
ms_dlc_status ms_dlc_run_local(const ms_vehicle_params *vp, const ms_dlc_opts *o, const ms_lane_params *lp,
                               const int32_t *thesis_mdeg, ms_trace *trace, ms_dlc_result *res);

/* Static name of a status. */
const char *ms_dlc_status_name(ms_dlc_status s);

#endif
