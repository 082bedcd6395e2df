/* ms_turn.h - the low-speed steady turn of METHOD.md section 3.
 *
 * The steering demand is the fraction STEP(t, 0, 0, ramp_s, 1) (cubic) with
 * the linear mapping, so each wheel follows STEP(...) x its maximum as in the
 * thesis.  The steering provider runs every steer_period_us, the model every
 * dt_s (angles held in between).  Speed is held by the model's velocity
 * controller.  In the window [window_start_s, duration_s]:
 *   - three-point radius of the outer front wheel's curb point (eq. 4.1-4.5),
 *     points at equal time intervals starting at window_start_s, the interval
 *     chosen as close to a third of a revolution as the window allows (best
 *     conditioned triple; any triple gives the same radius on a true circle);
 *   - least-squares circle of the same marker over the whole window;
 *   - radius of the CoG path (least squares);
 *   - max |slip| over all tires and the wheel where it occurs;
 *   - lateral acceleration both ways, roll, yaw rate (window means);
 *   - min Fz over all tires.
 * The steady check compares the first and second half of the window.
 */
#ifndef MS_TURN_H
#define MS_TURN_H

#include <stdbool.h>
#include <stdint.h>

#include "ms_model.h"
#include "ms_steer.h"
#include "ms_steer_provider.h"
#include "ms_trace.h"

typedef struct {
    ms_model_kind model;
    double speed_mps;            /* target speed; default 10 km/h */
    double duration_s;           /* default 50 */
    double window_start_s;       /* default 25 */
    double ramp_s;               /* STEP from 0 to 1 over [0, ramp_s]; default 10 */
    double dt_s;                 /* model step; default MS_TURN_DEFAULT_DT_S */
    uint32_t steer_period_us;    /* provider period; default 10000 */
    bool early_stop;             /* stop once settled and report the settled circle's figures
                                    (within 0.1 mm / 0.001 deg of the full run; tested); default false */
    double steady_radius_tol_mm; /* half-window radius difference allowed; default 0.5 */
    double steady_speed_tol;     /* relative speed deviation allowed; default 0.01 */
} ms_turn_opts;

#define MS_TURN_DEFAULT_DT_S 0.005

/* Why a window was judged not steady (bit set). */
#define MS_TURN_NS_RADIUS_DRIFT 0x01u  /* the two half-window radii differ by more than the tolerance */
#define MS_TURN_NS_SPEED        0x02u  /* speed left the tolerance band around the target */
#define MS_TURN_NS_SLIP_DRIFT   0x04u  /* max slip of the halves differs by more than 0.01 deg */
#define MS_TURN_NS_LIFTOFF      0x08u  /* a wheel lifted off in the window */
#define MS_TURN_NS_NO_CIRCLE    0x10u  /* the path is not a circle (degenerate fit) */
#define MS_TURN_NS_LOST         0x20u  /* the run ended before its time: the vehicle spun out or
                                          left the model's range (lost_reason, lost_at_s) */

/* Why a turn ended before its time (MS_TURN_NS_LOST). */
typedef enum {
    MS_TURN_LOST_NONE = 0,
    MS_TURN_LOST_SPIN_OUT,       /* the body slip angle passed MS_TURN_SPIN_OUT_DEG: the vehicle spins */
    MS_TURN_LOST_SPEED_LOW,      /* its speed fell below the model's range (MS_VEH_MIN_SPEED_MPS) */
    MS_TURN_LOST_SPEED_HIGH,     /* its speed rose above the model's range (MS_VEH_MAX_SPEED_MPS) */
    MS_TURN_LOST_NOT_FINITE      /* the model's state stopped being finite */
} ms_turn_lost;

/* |body slip angle| (atan2(v, u) at the CoG) beyond which the vehicle is
 * taken to spin: no vehicle turning on its wheels' circle comes near it (a
 * CoG a whole radius behind the steered axle gives 45 deg). */
#define MS_TURN_SPIN_OUT_DEG 60.0

typedef enum {
    MS_TURN_OK = 0,
    MS_TURN_E_OPTS,              /* an option out of range (error.field names it) */
    MS_TURN_E_MODEL,             /* the model refused params or an input (model_err says why) */
    MS_TURN_E_PROVIDER           /* the steering provider returned an error */
} ms_turn_status;

typedef struct {
    ms_turn_status status;
    const char *field;           /* option or parameter at fault (static string) */
    ms_vehicle_error model_err;
    int provider_rc;
    /* figures (valid when status == MS_TURN_OK) */
    double radius_mm;            /* three-point, curb-to-curb */
    double radius_lsq_mm;        /* least squares, curb-to-curb */
    double radius_cog_mm;        /* least squares, CoG */
    double max_slip_deg;         /* max |slip| over all tires in the window */
    int max_slip_wheel;          /* ms_wheel_index of it */
    double lat_acc_cog_g;        /* window mean, horizontal frame */
    double lat_acc_body_g;       /* window mean, body-fixed accelerometer */
    double roll_deg;             /* window mean */
    double yaw_rate_dps;         /* window mean */
    double min_fz_n;             /* min over tires and window */
    double mean_speed_mps, max_speed_dev_mps;
    double radius_half1_mm, radius_half2_mm;  /* LSQ radius of each half window */
    bool steady;
    unsigned not_steady;         /* MS_TURN_NS_* */
    double simulated_s;          /* < duration_s when stopped early */
    bool stopped_early;          /* figures are those of the settled state (early_stop) */
    uint8_t n_axles;
    bool left_turn;              /* sense of the turn (from the measured yaw rate) */
    /* a run that ended before its time (status OK, not steady, MS_TURN_NS_LOST): the
     * state of the last sample the model gave; the figures cover the window up to it */
    ms_turn_lost lost;
    double lost_at_s, lost_speed_mps, lost_body_slip_deg, lost_yaw_rate_dps;
} ms_turn_result;

/* Defaults of METHOD.md section 3 (nonlinear model, 10 km/h, 50 s, window 25 s, ...). */
void ms_turn_opts_default(ms_turn_opts *o);

/* Run the turn with steering from provider(ctx); trace may be NULL.  Returns res->status. */
ms_turn_status ms_turn_run(const ms_vehicle_params *vp, const ms_turn_opts *o,
                           ms_steer_provider provider, void *ctx, ms_trace *trace,
                           ms_turn_result *res);

/* Convenience for the GA: the in-process steering core of these maximum angles
 * on this vehicle (ms_steercfg_local_core), run the turn. */
ms_turn_status ms_turn_run_local(const ms_vehicle_params *vp, const ms_turn_opts *o,
                                 const int32_t *thesis_mdeg, ms_trace *trace, ms_turn_result *res);

/* The cubic STEP of METHOD.md section 3. */
double ms_step_cubic(double t, double t0, double h0, double t1, double h1);

/* Static name of a turn status. */
const char *ms_turn_status_name(ms_turn_status s);

/* Static key=value name of a lost reason ("spin-out", "speed-below-model-range", ...). */
const char *ms_turn_lost_name(ms_turn_lost l);

#endif
