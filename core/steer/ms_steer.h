/* ms_steer.h - the fixed-point steering core: demand + speed -> per-wheel angles.
 *
 * One call of ms_steer_step() per fixed time step (the step length is fixed at
 * init).  Integer arithmetic only; no globals, no allocation, no I/O: the state
 * is the caller's ms_steer struct.  Time is an argument (microseconds on any
 * monotonic clock, wrap-around safe).
 *
 * Per step: supervision of the inputs -> mapping (linear or Ackermann) ->
 * speed-dependent all-wheel-steer blend -> saturation at each wheel's
 * mechanical limit -> per-wheel slew-rate limit.
 */
#ifndef MS_STEER_H
#define MS_STEER_H

#include <stdbool.h>
#include <stdint.h>

#include "ms_config.h"
#include "ms_fixed.h"

typedef enum {
    MS_MAP_LINEAR = 0,      /* every wheel in proportion to its own maximum */
    MS_MAP_ACKERMANN = 1    /* axle 1 inner from the demand, the rest by METHOD.md eq. 5.4/5.5 */
} ms_mapping;

typedef enum {
    MS_DEMAND_FRACTION = 0, /* value = signed fraction of full lock, [-1, 1], + = left */
    MS_DEMAND_ANGLE = 1     /* value = angle of axle 1's inner wheel in rad, + = left */
} ms_demand_kind;

/* Status bits of ms_steer_output.status. */
#define MS_ST_SAFE            0x0001u  /* safe state active: fronts hold, rears ramp to 0 */
#define MS_ST_DEMAND_TIMEOUT  0x0002u  /* no fresh demand within demand_timeout_us */
#define MS_ST_DEMAND_RANGE    0x0004u  /* demand outside its allowed range */
#define MS_ST_SPEED_MISSING   0x0008u  /* speed signal invalid or older than speed_timeout_us */
#define MS_ST_SPEED_RANGE     0x0010u  /* speed outside [-speed_max, speed_max] */
#define MS_ST_SATURATED       0x0020u  /* some wheel clipped at its mechanical limit this step */
#define MS_ST_RATE_LIMITED    0x0040u  /* some wheel slew-limited this step */
#define MS_ST_REAR_FADED      0x0080u  /* low-speed-only axles not at full authority */
#define MS_ST_BAD_INPUT       0x0100u  /* in == NULL, unknown mode or demand kind */

/* The steering strategy: how the authority a(v) of the low-speed-only (rear)
 * axles follows the speed v (docs/steering.md, "Steering strategies").  The
 * rear axles' inner angle is a times their low-speed (counter-phase) angle, so
 * a < 0 steers them in phase with the front.  Every schedule is continuous and
 * non-increasing in v, and the falling-speed branch is the same curve with
 * every threshold lowered by aws_hysteresis_mps (a play operator between the
 * two: no jump at any transition speed). */
typedef enum {
    MS_AWS_FADE = 0,    /* a = 1 up to aws_fade_start, linear to 0 at aws_fade_end, 0 above (the default) */
    MS_AWS_PHASE = 1,   /* as FADE up to aws_inphase_start (>= fade_end), then linear to -aws_inphase_gain at
                         * aws_inphase_end and held there: counter-phase at low speed, in phase above */
    MS_AWS_LOCKED = 2   /* a = 0 at every speed: the rear axles never steer (the fade speeds are not used) */
} ms_aws_strategy;

typedef struct {
    uint32_t step_us;              /* fixed step length, > 0 */
    uint32_t demand_timeout_us;    /* demand older than this -> safe state */
    uint32_t speed_timeout_us;     /* speed older than this -> safe state */
    ms_q16_t speed_max_mps;        /* |speed| beyond this -> out of range */
    ms_q16_t aws_fade_start_mps;   /* rear authority 1 up to here (rising speed) */
    ms_q16_t aws_fade_end_mps;     /* rear authority 0 from here (rising speed) */
    ms_q16_t aws_hysteresis_mps;   /* falling speed uses the thresholds shifted down by this */
    /* The strategy (zero = MS_AWS_FADE, today's schedule: a zero-initialised
     * tail of this struct reproduces it exactly).  The in-phase fields are
     * read by MS_AWS_PHASE only. */
    ms_aws_strategy aws_strategy;
    ms_q16_t aws_inphase_start_mps;/* Q15.16 m/s: in-phase ramp from 0 starts here (rising speed) */
    ms_q16_t aws_inphase_end_mps;  /* Q15.16 m/s: authority -aws_inphase_gain from here (rising speed) */
    ms_q29_t aws_inphase_gain;     /* Q2.29 in (0, 1]: in-phase rear angle / counter-phase rear angle */
} ms_steer_params;

typedef struct {
    ms_demand_kind demand_kind;
    ms_q29_t demand;               /* see ms_demand_kind */
    uint32_t demand_time_us;       /* when the demand was produced/received */
    bool speed_valid;              /* false: the speed signal is missing */
    ms_q16_t speed_mps;            /* vehicle speed, + forward */
    uint32_t speed_time_us;        /* when the speed was produced/received */
    ms_mapping mapping;
} ms_steer_input;

typedef struct {
    ms_q29_t angle_rad[MS_MAX_AXLES][MS_WHEELS_PER_AXLE];  /* command per wheel, ISO sign */
    ms_q29_t rear_authority;       /* blend factor of the low-speed-only axles, [-aws_inphase_gain, 1] */
    uint32_t status;               /* MS_ST_* */
} ms_steer_output;

/* Caller-owned state.  Private: the fields (names ending in '_') are read and
 * written by ms_steer.c only (tests/lint/private.sh checks every other file);
 * use the functions of this header. */
typedef struct {
    ms_steer_cfg cfg_;
    ms_steer_params par_;
    ms_q29_t angle_rad_[MS_MAX_AXLES][MS_WHEELS_PER_AXLE];  /* last command */
    ms_q29_t rear_authority_;
    /* The Ackermann constants in the singularity-free form of eq. 5.4
     * (docs/steering.md): with i, o the magnitudes of an axle's maxima,
     * sprod = sin(i) sin(o), sdiff = sin(i - o),
     * delta_o = atan2(sin(d) sprod, cos(d) sprod + sin(d) sdiff);
     * w/l of eq. 5.5 = sdiff / sprod. */
    ms_q29_t ack_sprod_q29_[MS_MAX_AXLES];
    ms_q29_t ack_sdiff_q29_[MS_MAX_AXLES];
    ms_q29_t slew_step_q29_[MS_MAX_AXLES][MS_WHEELS_PER_AXLE];  /* max |change| per step */
    uint8_t ref_axle_;                         /* "axle 1": the first steered axle */
    bool has_low_speed_axle_;                  /* some steered axle is low_speed_only */
} ms_steer;

typedef enum {
    MS_STEER_OK = 0,
    MS_STEER_E_CONFIG,             /* the configuration failed ms_config_validate() */
    MS_STEER_E_PARAMS              /* step_us == 0, fade thresholds out of order, ... */
} ms_steer_init_result;

/* Check params alone (not the cfg-dependent slew resolution); on error *field
 * (if non-NULL) names the bad field.  Rules: step_us in 1..1e6; both timeouts
 * in step_us..2^31-1; speed_max_mps > 0; 0 <= aws_hysteresis_mps <=
 * aws_fade_start_mps < aws_fade_end_mps; aws_strategy one of MS_AWS_*; for
 * MS_AWS_PHASE also aws_fade_end_mps <= aws_inphase_start_mps <
 * aws_inphase_end_mps and 0 < aws_inphase_gain <= 1. */
ms_steer_init_result ms_steer_params_validate(const ms_steer_params *par, const char **field);

/* Validate cfg and params and put the core in its reset state (all wheels 0).
 * Also E_PARAMS ("step_us") when a wheel's slew limit times step_us is below
 * one Q2.29 LSB per step (the wheel could never move). */
ms_steer_init_result ms_steer_init(ms_steer *s, const ms_steer_cfg *cfg, const ms_steer_params *par);

/* Return to the reset state (all wheels 0, the rear authority of the strategy
 * at standstill: 1, or 0 when locked) keeping configuration and params. */
void ms_steer_reset(ms_steer *s);

/* The freshness rule of every input: a value time-stamped t_us is fresh at
 * now_us while (uint32_t)(now_us - t_us) <= timeout_us (wrap-around safe), so a
 * time stamp "in the future" (age >= 2^31 > any valid timeout) is stale too. */
static inline bool ms_steer_fresh(uint32_t now_us, uint32_t t_us, uint32_t timeout_us)
{
    return (uint32_t)(now_us - t_us) <= timeout_us;
}

/* One fixed step at time now_us: fills *out and returns out->status.
 * The demand (speed) is fresh by ms_steer_fresh with its time stamp and
 * timeout.  Any of the reasons DEMAND_TIMEOUT, DEMAND_RANGE, SPEED_MISSING,
 * SPEED_RANGE, BAD_INPUT sets MS_ST_SAFE for this step; the first step with
 * valid input leaves it.
 * s == NULL or out == NULL: returns MS_ST_BAD_INPUT | MS_ST_SAFE, touches nothing. */
uint32_t ms_steer_step(ms_steer *s, const ms_steer_input *in, uint32_t now_us, ms_steer_output *out);

/* The same step for a caller that has decided the freshness of its inputs
 * itself (a receiver tracking its frames, such as ms_node): demand_fresh and
 * speed_fresh take the place of the time-stamp checks (in->demand_time_us and
 * in->speed_time_us are not read); a speed that is not fresh or not
 * in->speed_valid is missing.  Everything else as ms_steer_step. */
uint32_t ms_steer_step_fresh(ms_steer *s, const ms_steer_input *in, bool demand_fresh, bool speed_fresh,
                             ms_steer_output *out);

/* The configuration and the parameters the core was initialised with. */
static inline const ms_steer_cfg *ms_steer_config(const ms_steer *s) { return &s->cfg_; }
static inline const ms_steer_params *ms_steer_params_of(const ms_steer *s) { return &s->par_; }

/* The command of the last step (0 after init / reset) of wheel [axle][side]; axle < MS_MAX_AXLES. */
static inline ms_q29_t ms_steer_angle(const ms_steer *s, unsigned axle, unsigned side)
{
    return s->angle_rad_[axle][side];
}

/* The rear (low-speed-only) axles' authority after the last step, Q2.29 in
 * [-aws_inphase_gain, 1] (negative: in phase with the front). */
static inline ms_q29_t ms_steer_rear_authority(const ms_steer *s) { return s->rear_authority_; }

/* The largest change of wheel [axle][side]'s command in one step (its slew
 * limit times step_us, rounded down), Q2.29; axle < MS_MAX_AXLES. */
static inline ms_q29_t ms_steer_slew_step(const ms_steer *s, unsigned axle, unsigned side)
{
    return s->slew_step_q29_[axle][side];
}

/* The reference axle ("axle 1" of the demand): the first steered axle. */
static inline unsigned ms_steer_ref_axle(const ms_steer *s) { return s->ref_axle_; }

/* The Ackermann constants of axle `axle` that every step uses (Q2.29, see the
 * struct): w/l of eq. 5.5 is *sdiff / *sprod.  Both 0 for an unsteered axle. */
void ms_steer_ackermann_consts(const ms_steer *s, unsigned axle, ms_q29_t *sprod, ms_q29_t *sdiff);

/* The range rule ms_steer_step applies (MS_ST_DEMAND_RANGE outside it), for
 * receivers that check before they pass a demand on: a fraction in [-1, 1], an
 * angle within |max_inner_rad| of axle 1 (the first steered axle).  False for
 * s == NULL or an unknown kind. */
bool ms_steer_demand_in_range(const ms_steer *s, ms_demand_kind kind, ms_q29_t demand);

/* The same for the speed: |speed_mps| <= speed_max_mps (else MS_ST_SPEED_RANGE).  False for s == NULL. */
bool ms_steer_speed_in_range(const ms_steer *s, ms_q16_t speed_mps);

/* Static lower-case name of one MS_ST_* bit ("safe", "demand_timeout", ...);
 * "unknown" for anything that is not exactly one defined bit. */
const char *ms_steer_status_bit_name(uint32_t bit);

/* Defaults for the reference 8x8: 10 ms step, 50 ms timeouts, speed_max
 * 120 km/h, rear axles fade out from 20 to 40 km/h (3 km/h hysteresis;
 * MS_AWS_FADE, in-phase fields 0). */
extern const ms_steer_params ms_steer_params_default;

/* The defaults with the other strategies: counter-phase faded out 20 -> 40 km/h,
 * then in phase 40 -> 60 km/h to a quarter of the counter-phase angle
 * (aws_inphase_gain 1/4); and the rear axles locked at every speed. */
extern const ms_steer_params ms_steer_params_phase;
extern const ms_steer_params ms_steer_params_locked;

#endif
