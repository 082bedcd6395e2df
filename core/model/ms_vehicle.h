/* ms_vehicle.h - nonlinear multi-axle vehicle model (plane motion + roll).
 *
 * 2 to MS_MAX_AXLES axles, two wheels each, ISO 8855 axes (x forward, y left,
 * z up; positive steer, yaw and roll angles are right-handed about z and x,
 * so a left turn has r > 0 and rolls the body to the right: roll > 0).
 *
 * Degrees of freedom: x, y, yaw of the body in the plane, longitudinal and
 * lateral velocity, yaw rate, sprung-mass roll (with roll stiffness and
 * damping), spin of every wheel, a first-order lateral relaxation state per
 * tire, and the integral state of the velocity controller.  Vertical loads are
 * quasi-static: static distribution over the axles from the suspension
 * stiffnesses (the 3+ axle case is statically indeterminate), longitudinal
 * transfer through the same compliance, lateral transfer per axle through roll
 * stiffness/damping share, roll-centre height and unsprung mass.  Each wheel's
 * suspension travel (pitch deflection and roll at half the track) meets a bump
 * and a rebound stop with their own rates; a stop's force pair adds to its
 * axle's roll moment.  A wheel whose load would go negative leaves the ground:
 * Fz = 0, no tire force, flagged; its axle then carries its whole load on the
 * other wheel and no more roll moment than that, the rest of the body's roll
 * moment goes to the other axles through the roll equation (docs/model.md,
 * "Suspension travel and wheel lift-off").  Tires: PAC2002 (ms_tire.h).
 *
 * Integrator: fixed step, semi-implicit Euler (velocities first, positions
 * from the mean heading of the step, so a steady circle is traced without the
 * radial drift of plain Euler); the stiff wheel-spin mode is integrated
 * linearly implicitly (stable at any step).  A fixed point of the discrete map
 * is exactly the continuous steady state, so steady-turn figures do not
 * depend on the step; see docs/model.md for the convergence study.
 *
 * No allocation, no I/O, no globals: the state is the caller's ms_vehicle.
 */
#ifndef MS_VEHICLE_H
#define MS_VEHICLE_H

#include <stdbool.h>
#include <stdint.h>

#include "ms_config.h"
#include "ms_pose.h"
#include "ms_real.h"
#include "ms_tire.h"

#define MS_VEH_MIN_SPEED_MPS MS_R(0.5)    /* below this slip definitions degenerate */
#define MS_VEH_MAX_SPEED_MPS MS_R(45.0)   /* 162 km/h: beyond any use of this model */
#define MS_VEH_MAX_STEER_RAD MS_R(1.0472) /* 60 deg: beyond it the kinematics are meaningless */
#define MS_VEH_MAX_ROLL_RAD MS_R(0.5236)  /* 30 deg of body roll: the vehicle is rolling over */

/* Per-axle parameters.  Names are the vehicle-file keys of section [axleN]. */
typedef struct {
    ms_real x_m;                  /* axle position from the CoG, + ahead; strictly decreasing */
    ms_real track_m;              /* wheel centre to wheel centre, > 0 */
    ms_real unsprung_mass_kg;     /* both wheels of the axle together, >= 0 */
    ms_real spring_rate_n_per_m;  /* vertical wheel rate of ONE wheel, > 0 (load distribution) */
    ms_real roll_stiffness_share; /* share of the total roll stiffness and damping, >= 0, sum 1 */
    ms_real roll_centre_height_m; /* roll-centre height above ground, >= 0 */
    /* suspension travel limits: travel from the static ride height to the stop
     * (compression = bump, extension = rebound), each in (0, 1] m, and the stop's
     * rate at the wheel, > 0 (docs/model.md, "Suspension travel and wheel lift-off") */
    ms_real bump_travel_m;
    ms_real rebound_travel_m;
    ms_real bump_stop_rate_n_per_m;
    ms_real rebound_stop_rate_n_per_m;
    ms_real drive_share;          /* share of the drive torque, >= 0, sum 1 */
} ms_axle_params;

/* Whole-vehicle parameters.  Names are the vehicle-file keys of section [vehicle]. */
typedef struct {
    uint8_t n_axles;                       /* 2..MS_MAX_AXLES */
    ms_real mass_kg;                       /* total, with unsprung masses */
    ms_real cog_height_m;                  /* total CoG above ground */
    ms_real yaw_inertia_kgm2;              /* total, about the CoG */
    ms_real roll_inertia_kgm2;             /* sprung mass about its own CoG (x axis) */
    ms_real roll_stiffness_nm_per_rad;     /* total suspension roll stiffness */
    ms_real roll_damping_nms_per_rad;      /* total suspension roll damping */
    ms_real wheel_inertia_kgm2;            /* spin inertia of one wheel with its drive line share */
    ms_real drive_torque_max_nm;           /* total at the wheels, throttle = 1 */
    ms_real brake_torque_max_nm;           /* per wheel, brake demand = 1 */
    ms_real drag_area_m2;                  /* Cd * A */
    ms_real air_density_kg_per_m3;
    ms_real body_front_m;                  /* CoG to the front body corners, > 0 */
    ms_real body_rear_m;                   /* CoG to the rear body corners, > 0 */
    ms_real body_width_m;                  /* corner to corner across, > 0 */
    ms_real overall_width_m;               /* widest point (sizes the lane-change course), >= body_width_m */
    ms_real speed_kp_per_mps;              /* velocity controller: demand per m/s of error */
    ms_real speed_ki_per_m;                /* velocity controller: demand per m of integrated error */
    ms_axle_params axle[MS_MAX_AXLES];
    ms_tire_params tire;                   /* the same tire on every wheel */
} ms_vehicle_params;

/* Index of wheel `side` (MS_LEFT/MS_RIGHT) of axle `a` in the per-wheel arrays. */
static inline unsigned ms_wheel_index(unsigned a, unsigned side) { return 2u * a + side; }

/* Body markers (indices into ms_vehicle_out.corner_*). */
enum { MS_CORNER_FL = 0, MS_CORNER_FR = 1, MS_CORNER_RL = 2, MS_CORNER_RR = 3 };

/* Everything one step reports; world coordinates are the ground frame x, y. */
typedef struct {
    ms_real t_s;                           /* simulated time after this step */
    ms_real x_m, y_m, yaw_rad;             /* CoG position and heading */
    ms_real corner_x_m[4], corner_y_m[4];  /* body corners FL, FR, RL, RR */
    ms_real curb_x_m[2], curb_y_m[2];      /* SAE J695 curb point outside front wheel [MS_LEFT/RIGHT] */
    ms_real u_mps, v_mps;                  /* body-fixed velocity of the CoG */
    ms_real speed_mps;                     /* |velocity| of the CoG */
    ms_real yaw_rate_radps;
    ms_real roll_rad, roll_rate_radps;
    ms_real lat_acc_cog_mps2;              /* horizontal-frame lateral acceleration v_dot + u r */
    ms_real lat_acc_body_mps2;             /* body-fixed accelerometer: a_y cos(roll) + g sin(roll) */
    ms_real lon_acc_mps2;                  /* u_dot - v r */
    ms_real throttle, brake;               /* velocity-controller demands, [0, 1] */
    ms_real steer_rad[MS_MAX_WHEELS];      /* applied per-wheel steer angle */
    ms_real slip_rad[MS_MAX_WHEELS];       /* tire slip angle (ISO, ms_tire.h), relaxed */
    ms_real kappa[MS_MAX_WHEELS];          /* longitudinal slip */
    ms_real fx_n[MS_MAX_WHEELS], fy_n[MS_MAX_WHEELS], fz_n[MS_MAX_WHEELS];  /* wheel axes */
    uint16_t lifted;                       /* bit ms_wheel_index set: that wheel is off the ground, Fz = 0 */
    uint16_t on_stop;                      /* bit ms_wheel_index set: that wheel's suspension is on a stop */
    uint8_t n_axles;
} ms_vehicle_out;

typedef enum {
    MS_VEH_OK = 0,
    MS_VEH_E_PARAM,        /* a parameter outside its range (see ms_vehicle_error.field) */
    MS_VEH_E_TIRE,         /* the tire parameters failed ms_tire_check() */
    MS_VEH_E_STEER_RANGE,  /* a steer angle non-finite or beyond MS_VEH_MAX_STEER_RAD */
    MS_VEH_E_SPEED_RANGE,  /* target or actual speed outside [MIN, MAX]_SPEED */
    MS_VEH_E_DT,           /* dt non-finite, <= 0 or > 0.02 s */
    MS_VEH_E_NONFINITE,    /* the state became non-finite (never expected; a bug if seen) */
    MS_VEH_E_ROLLOVER      /* the body rolled beyond MS_VEH_MAX_ROLL_RAD: the vehicle is rolling over */
} ms_veh_status;

typedef struct {
    ms_veh_status code;
    const char *field;     /* static name of the offending parameter or input */
} ms_vehicle_error;

/* Initial condition: straight running at speed_mps from (x, y, yaw). */
typedef struct {
    ms_real dt_s;          /* fixed step, (0, 0.02] s */
    ms_real speed_mps;     /* initial forward speed, within the speed range */
    ms_real x_m, y_m, yaw_rad;
} ms_vehicle_init_opts;

/* Largest model step either model accepts, s. */
#define MS_VEH_MAX_DT_S MS_R(0.02)

/* Check an initial condition (both models): MS_VEH_OK, or the code and field in *err. */
ms_veh_status ms_vehicle_init_opts_check(const ms_vehicle_init_opts *ic, ms_vehicle_error *err);

/* Caller-owned model state; fields are private to ms_vehicle.c. */
typedef struct {
    ms_vehicle_params p;
    ms_real dt;
    /* derived at init */
    ms_real m_s, h_s, d_roll, hrc_avg, ixx_eff;
    ms_real fz_static[MS_MAX_WHEELS];
    ms_real lon_coef[MS_MAX_AXLES];        /* axle load change per N m of pitch moment */
    ms_real lat_coef[MS_MAX_AXLES];        /* sprung-mass lateral share * h_rc / track */
    /* state */
    ms_pose pose;                          /* time, CoG position, heading */
    ms_real u, v, r, phi, phid, speed_int;
    ms_real omega[MS_MAX_WHEELS];
    ms_real alpha_rel[MS_MAX_WHEELS];
    ms_real delta_last[MS_MAX_WHEELS], cd[MS_MAX_WHEELS], sd[MS_MAX_WHEELS];  /* cos/sin cache */
    ms_real ay_prev, ax_prev;              /* accelerations of the previous step (load transfer) */
} ms_vehicle;

/* Check every parameter; fills *err (code + field name) and returns the code. */
ms_veh_status ms_vehicle_check(const ms_vehicle_params *p, ms_vehicle_error *err);

/* Check params, copy them into *v and set the initial state; on error *v is unusable. */
ms_veh_status ms_vehicle_init(ms_vehicle *v, const ms_vehicle_params *p,
                              const ms_vehicle_init_opts *ic, ms_vehicle_error *err);

/* Return to the initial condition *ic keeping the parameters. */
ms_veh_status ms_vehicle_reset(ms_vehicle *v, const ms_vehicle_init_opts *ic, ms_vehicle_error *err);

/* One step of dt: per-wheel steer angles steer_rad[ms_wheel_index(a, side)]
 * (rad, ISO), target speed for the velocity controller; fills *out.  An out-of-
 * range input leaves the state unchanged and returns the error. */
ms_veh_status ms_vehicle_step(ms_vehicle *v, const ms_real *steer_rad, ms_real target_speed_mps,
                              ms_vehicle_out *out, ms_vehicle_error *err);

/* Body corners and curb points of out at its CoG (out->x_m, y_m), heading
 * cos/sin cpsi/spsi and front-wheel steer sines/cosines [MS_LEFT/RIGHT]; the
 * marker geometry both models share. */
void ms_vehicle_out_markers(const ms_vehicle_params *p, ms_real cpsi, ms_real spsi, const ms_real *sin_steer,
                            const ms_real *cos_steer, ms_vehicle_out *out);

/* Static vertical load of wheel i (N) as the model distributes it at rest. */
ms_real ms_vehicle_static_fz(const ms_vehicle *v, unsigned wheel);

/* The built-in reference 8x8 (core/model/ms_vehicle_ref.c; documented in docs/model.md). */
extern const ms_vehicle_params ms_vehicle_ref8x8;

/* Human-readable, static name of a status. */
const char *ms_vehicle_status_name(ms_veh_status s);

#endif
