/* ms_maneuver.h - the one maneuver loop of the simulator and the HIL plant.
 *
 * Every maneuver (the steady turn, the lane changes, steerplant over CAN) is
 * this loop with its own demand function and observers:
 *
 *   time runs on an integer microsecond grid, t_k = k * dt_us, so the
 *   steering periods and the model steps never drift apart;
 *   at the first step with t_k >= the next steering time, the demand function
 *   gives the steering input (demand kind, value, mapping), the engine adds the
 *   speed signal (the last model output's speed, the target speed before the
 *   first step) and the time stamps t_k, and calls the steering provider
 *   (ms_steer_provider.h: the in-process core, or the CAN bus);
 *   the provider's wheel angles are held (zero-order hold) until its next call;
 *   the model (ms_model.h, nonlinear or bicycle) steps every dt_s at the
 *   target speed of its velocity controller;
 *   after each step the model output, converted once into an ms_sample (the
 *   double-precision view every consumer reads), goes to every observer
 *   (metrics, traces, course cost, ...); an observer may end the run.
 *
 * Caller-owned state, no globals, no allocation: runs may go in parallel threads.
 */
#ifndef MS_MANEUVER_H
#define MS_MANEUVER_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "ms_model.h"
#include "ms_steer.h"
#include "ms_steer_provider.h"

/* One model step's output in double precision (ms_vehicle_out, whatever
 * ms_real is), at the end of the step. */
typedef struct {
    uint64_t t_us;                             /* end of the step on the engine's grid */
    double t_s;                                /* the model's own time at the end of the step */
    double x_m, y_m, yaw_rad;                  /* CoG */
    double corner_x_m[4], corner_y_m[4];       /* body corners FL, FR, RL, RR */
    double curb_x_m[2], curb_y_m[2];           /* curb point outside front-left / front-right wheel */
    double u_mps, v_mps, speed_mps, yaw_rate_radps, roll_rad, roll_rate_radps;
    double lat_acc_cog_mps2, lat_acc_body_mps2, lon_acc_mps2;
    double throttle, brake;
    double steer_pct;                          /* the maneuver's steering percentage (demand steer_pct) */
    double steer_rad[MS_MAX_WHEELS];
    double slip_rad[MS_MAX_WHEELS];
    double kappa[MS_MAX_WHEELS];
    double fx_n[MS_MAX_WHEELS], fy_n[MS_MAX_WHEELS], fz_n[MS_MAX_WHEELS];
    uint16_t lifted;                           /* bit ms_wheel_index: that wheel is off the ground, Fz = 0 */
    uint16_t on_stop;                          /* bit ms_wheel_index: that wheel's suspension is on a stop */
    uint8_t n_axles;
} ms_sample;

/* The double-precision view of a model output at grid time t_us; the per-wheel
 * arrays are written for the 2 * o->n_axles wheels only (the engine's sample
 * starts all zero, so the others stay 0 there). */
void ms_sample_from_out(const ms_vehicle_out *o, uint64_t t_us, ms_sample *s);

/* What a maneuver steers with. */
typedef struct {
    /* Fill in->demand_kind, in->demand and in->mapping for the steering
     * period starting at t_us (the engine fills the rest). */
    void (*input)(void *ctx, uint64_t t_us, ms_steer_input *in);
    /* The steering percentage shown for sample s (ms_sample.steer_pct); NULL: 0. */
    double (*steer_pct)(void *ctx, const ms_sample *s);
    void *ctx;
} ms_maneuver_demand;

/* Something that watches the run; either callback may be NULL. */
typedef struct {
    /* After each provider call: the command applied from t_us on. */
    void (*on_command)(void *ctx, uint64_t t_us, const ms_steer_output *cmd);
    /* After each model step; true ends the run after this step (every
     * observer still sees the step). */
    bool (*on_sample)(void *ctx, const ms_sample *s);
    void *ctx;
} ms_maneuver_observer;

typedef struct {
    ms_model_kind model;
    double speed_mps;            /* velocity controller's target and the initial speed */
    double dt_s;                 /* model step: a whole number of microseconds, 1e-5 .. 0.02 s */
    double duration_s;           /* simulated: the whole steps of dt_s that fit, > 0 */
    uint32_t steer_period_us;    /* provider period, 1 .. 1000000 */
} ms_maneuver_opts;

typedef enum {
    MS_MAN_DONE = 0,             /* every step run */
    MS_MAN_STOPPED,              /* an observer ended the run */
    MS_MAN_E_OPTS,               /* an option out of range (field names it) */
    MS_MAN_E_MODEL,              /* the model refused params or an input (model_err) */
    MS_MAN_E_PROVIDER            /* the provider returned non-zero (provider_rc) */
} ms_maneuver_end;

typedef struct {
    ms_maneuver_end end;
    const char *field;           /* MS_MAN_E_OPTS: the option (static string) */
    ms_vehicle_error model_err;  /* MS_MAN_E_MODEL */
    int provider_rc;             /* MS_MAN_E_PROVIDER */
    uint64_t dt_us, n_steps;     /* the grid */
    uint64_t steps;              /* model steps done */
    ms_sample last;              /* the last step done (all zero when steps == 0) */
} ms_maneuver_result;

/* The grid of o: *dt_us (whole microseconds of dt_s) and *n_steps (whole steps
 * in duration_s); MS_MAN_DONE, or MS_MAN_E_OPTS with the option in *field. */
ms_maneuver_end ms_maneuver_grid(const ms_maneuver_opts *o, uint64_t *dt_us, uint64_t *n_steps,
                                 const char **field);

/* Run the loop above on vehicle vp.  Returns r->end. */
ms_maneuver_end ms_maneuver_run(const ms_vehicle_params *vp, const ms_maneuver_opts *o,
                                const ms_maneuver_demand *demand, ms_steer_provider provider, void *provider_ctx,
                                const ms_maneuver_observer *obs, size_t n_obs, ms_maneuver_result *r);

#endif
