/* ms_aws.c - the steering strategy as text, see ms_aws.h. */
#include "ms_aws.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "ms_fxbridge.h"
#include "ms_nodecfg.h"
#include "ms_textfile.h"

/* Only the aws_* fields of a preset's parameter set are used. */
typedef struct {
    const char *name;
    const ms_steer_params *set;
} preset;

/* The fade at other speeds: below the lane change's 80 km/h (fade-low) and reaching into it
 * (fade-high); docs/steering.md gives the reasons. */
static const ms_steer_params fade_low = {
    .aws_strategy = MS_AWS_FADE,
    .aws_fade_start_mps = MS_Q16_KMH_MILLI(5000),
    .aws_fade_end_mps = MS_Q16_KMH_MILLI(15000),
    .aws_hysteresis_mps = MS_Q16_KMH_MILLI(2000),
};
static const ms_steer_params fade_high = {
    .aws_strategy = MS_AWS_FADE,
    .aws_fade_start_mps = MS_Q16_KMH_MILLI(60000),
    .aws_fade_end_mps = MS_Q16_KMH_MILLI(100000),
    .aws_hysteresis_mps = MS_Q16_KMH_MILLI(3000),
};

/* fade, phase and locked are the core's own parameter sets (ms_steer.c). */
static const preset presets[] = {
    { "fade", &ms_steer_params_default },
    { "fade-low", &fade_low },
    { "fade-high", &fade_high },
    { "phase", &ms_steer_params_phase },
    { "locked", &ms_steer_params_locked },
};
#define N_PRESETS (sizeof presets / sizeof presets[0])

static ms_q29_t gain_q29(int32_t micro)
{
    /* x 2^29 / 1e6, rounded: 250000 -> MS_Q29_ONE / 4 exactly */
    return (ms_q29_t)(((int64_t)micro * MS_Q29_ONE + 500000) / 1000000);
}

static void apply_preset(const preset *p, ms_steer_params *par)
{
    const ms_steer_params *q = p->set;
    par->aws_strategy = q->aws_strategy;
    par->aws_fade_start_mps = q->aws_fade_start_mps;
    par->aws_fade_end_mps = q->aws_fade_end_mps;
    par->aws_hysteresis_mps = q->aws_hysteresis_mps;
    par->aws_inphase_start_mps = q->aws_inphase_start_mps;
    par->aws_inphase_end_mps = q->aws_inphase_end_mps;
    par->aws_inphase_gain = q->aws_inphase_gain;
}

static const preset *find_preset(const char *name)
{
    for (size_t i = 0; name && i < N_PRESETS; i++)
        if (!strcmp(presets[i].name, name))
            return &presets[i];
    return NULL;
}

int ms_aws_preset(const char *name, ms_steer_params *par)
{
    const preset *p = find_preset(name);
    if (!p)
        return -1;
    apply_preset(p, par);
    return 0;
}

const char *ms_aws_preset_names(void) { return "fade, fade-low, fade-high, phase, locked"; }

const char *ms_aws_kind_name(ms_aws_strategy s)
{
    switch (s) {
    case MS_AWS_FADE: return "fade";
    case MS_AWS_PHASE: return "phase";
    case MS_AWS_LOCKED: return "locked";
    }
    return "?";
}

static bool same_schedule(const ms_steer_params *a, const ms_steer_params *b)
{
    return a->aws_strategy == b->aws_strategy && a->aws_fade_start_mps == b->aws_fade_start_mps &&
           a->aws_fade_end_mps == b->aws_fade_end_mps && a->aws_hysteresis_mps == b->aws_hysteresis_mps &&
           a->aws_inphase_start_mps == b->aws_inphase_start_mps && a->aws_inphase_end_mps == b->aws_inphase_end_mps &&
           a->aws_inphase_gain == b->aws_inphase_gain;
}

const char *ms_aws_preset_of(const ms_steer_params *par)
{
    for (size_t i = 0; i < N_PRESETS; i++) {
        ms_steer_params t = *par;
        apply_preset(&presets[i], &t);
        if (same_schedule(&t, par))
            return presets[i].name;
    }
    return NULL;
}

/* ---- node-configuration keys -------------------------------------------- */

enum { K_STRATEGY, K_FADE_START, K_FADE_END, K_HYST, K_IN_START, K_IN_END, K_GAIN };
static const char *const key_names[MS_AWS_N_KEYS] = {
    "aws_strategy", "aws_fade_start_kmh", "aws_fade_end_kmh", "aws_hysteresis_kmh",
    "aws_inphase_start_kmh", "aws_inphase_end_kmh", "aws_inphase_gain",
};

void ms_aws_keys_init(ms_aws_keys *k) { memset(k, 0, sizeof *k); }

bool ms_aws_is_key(const char *key, unsigned *idx)
{
    for (unsigned i = 0; i < MS_AWS_N_KEYS; i++)
        if (!strcmp(key, key_names[i])) {
            if (idx)
                *idx = i;
            return true;
        }
    return false;
}

/* A decimal number lo..hi with at most `decimals` decimals, times 10^decimals. */
static int scaled(const char *s, double lo, double hi, int decimals, int32_t *out)
{
    double v;
    if (ms_text_number(s, &v) != 0 || !(v >= lo && v <= hi))
        return -1;
    const double m = v * pow(10.0, decimals);
    if (fabs(m - round(m)) > 1e-6)   /* more decimals: refused, not rounded */
        return -1;
    *out = (int32_t)lround(m);
    return 0;
}

int ms_aws_keys_parse(ms_aws_keys *k, unsigned idx, unsigned line, const char *val, const char *field, char *err,
                      size_t errlen)
{
    if (idx >= MS_AWS_N_KEYS)
        return ms_text_errf(err, errlen, "%s: not a strategy key", field);
    if (k->line[idx])
        return ms_text_errf(err, errlen, "%s: given twice (first on line %u)", field, k->line[idx]);
    if (idx == K_STRATEGY) {
        if (!find_preset(val))
            return ms_text_errf(err, errlen, "%s: '%s' is not a strategy (allowed: %s)", field, val,
                                ms_aws_preset_names());
        snprintf(k->preset, sizeof k->preset, "%s", val);
    } else if (idx == K_GAIN) {
        if (scaled(val, 0.0, 1.0, 6, &k->milli[idx]) != 0 || k->milli[idx] == 0)
            return ms_text_errf(err, errlen, "%s: '%s' is not allowed (allowed: a number in (0, 1] with at most 6 "
                                "decimals)", field, val);
    } else if (scaled(val, 0.0, 300.0, 3, &k->milli[idx]) != 0) {
        return ms_text_errf(err, errlen, "%s: '%s' is not allowed (allowed: km/h in [0, 300] with at most 3 decimals)",
                            field, val);
    }
    k->line[idx] = line ? line : 1u;
    return 0;
}

/* The key of a core field that ms_steer_params_validate named (or NULL: not a strategy field). */
static unsigned key_of_field(const char *field)
{
    static const char *const fields[MS_AWS_N_KEYS] = {
        "aws_strategy", "aws_fade_start_mps", "aws_fade_end_mps", "aws_hysteresis_mps",
        "aws_inphase_start_mps", "aws_inphase_end_mps", "aws_inphase_gain",
    };
    for (unsigned i = 0; field && i < MS_AWS_N_KEYS; i++)
        if (!strcmp(field, fields[i]))
            return i;
    return MS_AWS_N_KEYS;
}

static const char *rule_of(unsigned key)
{
    switch (key) {
    case K_FADE_START: return "aws_fade_start_kmh < aws_fade_end_kmh and >= aws_hysteresis_kmh";
    case K_FADE_END: return "aws_fade_end_kmh > aws_fade_start_kmh";
    case K_HYST: return "0 <= aws_hysteresis_kmh <= aws_fade_start_kmh";
    case K_IN_START: return "aws_inphase_start_kmh >= aws_fade_end_kmh";
    case K_IN_END: return "aws_inphase_end_kmh > aws_inphase_start_kmh";
    case K_GAIN: return "aws_inphase_gain in (0, 1]";
    default: return "a strategy of the core";
    }
}

int ms_aws_keys_apply(const ms_aws_keys *k, ms_steer_params *par, const char *name, char *err, size_t errlen)
{
    ms_steer_params p = *par;
    if (k->line[K_STRATEGY])
        apply_preset(find_preset(k->preset), &p);
    ms_q16_t *speed[MS_AWS_N_KEYS] = { NULL, &p.aws_fade_start_mps, &p.aws_fade_end_mps, &p.aws_hysteresis_mps,
                                       &p.aws_inphase_start_mps, &p.aws_inphase_end_mps, NULL };
    for (unsigned i = K_FADE_START; i <= K_IN_END; i++)
        if (k->line[i])
            *speed[i] = MS_Q16_KMH_MILLI(k->milli[i]);
    if (k->line[K_GAIN])
        p.aws_inphase_gain = gain_q29(k->milli[K_GAIN]);
    const char *field = NULL;
    if (ms_steer_params_validate(&p, &field) != MS_STEER_OK) {
        const unsigned key = key_of_field(field);
        if (key < MS_AWS_N_KEYS) {
            char what[200];
            ms_aws_describe(&p, what, sizeof what);
            if (k->line[key])
                return ms_text_errf(err, errlen, "%s:%u: %s: the schedule is not allowed (%s; allowed: %s)", name,
                                    k->line[key], key_names[key], what, rule_of(key));
            return ms_text_errf(err, errlen, "%s: %s (from %s): the schedule is not allowed (%s; allowed: %s)", name,
                                key_names[key], k->line[K_STRATEGY] ? "aws_strategy" : "the defaults", what,
                                rule_of(key));
        }
        /* another field (a timeout, the step): the caller's check names it */
    }
    *par = p;
    return 0;
}

/* ---- description --------------------------------------------------------- */

/* km/h to 0.001 (what a file or a preset gives; Q15.16 m/s is finer) */
static double kmh(ms_q16_t v) { return round(ms_q16_to_double(v) * 3.6 * 1000.0) / 1000.0; }

void ms_aws_describe(const ms_steer_params *par, char *buf, size_t n)
{
    const char *pre = ms_aws_preset_of(par);
    char head[32];
    snprintf(head, sizeof head, "%s%s%s", pre ? pre : ms_aws_kind_name(par->aws_strategy), pre ? "" : " (custom)",
             ":");
    switch (par->aws_strategy) {
    case MS_AWS_LOCKED:
        snprintf(buf, n, "%s rear axles locked at 0 at every speed", head);
        break;
    case MS_AWS_PHASE:
        snprintf(buf, n, "%s counter-phase 1 -> 0 over %g..%g km/h, in phase 0 -> -%g over %g..%g km/h, hysteresis %g km/h",
                 head, kmh(par->aws_fade_start_mps), kmh(par->aws_fade_end_mps),
                 ms_q29_to_double(par->aws_inphase_gain), kmh(par->aws_inphase_start_mps),
                 kmh(par->aws_inphase_end_mps), kmh(par->aws_hysteresis_mps));
        break;
    default:
        snprintf(buf, n, "%s counter-phase 1 -> 0 over %g..%g km/h, hysteresis %g km/h", head,
                 kmh(par->aws_fade_start_mps), kmh(par->aws_fade_end_mps), kmh(par->aws_hysteresis_mps));
        break;
    }
}

void ms_aws_print(FILE *f, const char *prefix, const ms_steer_params *par)
{
    const char *pre = ms_aws_preset_of(par);
    fprintf(f, "%sstrategy=%s\n", prefix, pre ? pre : "custom");
    fprintf(f, "%sstrategy_kind=%s\n", prefix, ms_aws_kind_name(par->aws_strategy));
    fprintf(f, "%sfade_start_kmh=%.3f\n%sfade_end_kmh=%.3f\n%shysteresis_kmh=%.3f\n", prefix,
            kmh(par->aws_fade_start_mps), prefix, kmh(par->aws_fade_end_mps), prefix, kmh(par->aws_hysteresis_mps));
    if (par->aws_strategy == MS_AWS_PHASE)
        fprintf(f, "%sinphase_start_kmh=%.3f\n%sinphase_end_kmh=%.3f\n%sinphase_gain=%.6f\n", prefix,
                kmh(par->aws_inphase_start_mps), prefix, kmh(par->aws_inphase_end_mps), prefix,
                ms_q29_to_double(par->aws_inphase_gain));
}

double ms_aws_authority_at(const ms_steer_params *par, double speed_mps)
{
    ms_steer s;
    ms_steer_params p = *par;
    p.speed_max_mps = INT32_MAX;   /* any speed: this is the schedule alone */
    if (ms_steer_init(&s, &ms_cfg_original, &p) != MS_STEER_OK)
        return NAN;
    const ms_steer_input in = { MS_DEMAND_FRACTION, 0, 0u, true, ms_q16_from_double(fabs(speed_mps)), 0u,
                                MS_MAP_LINEAR };
    ms_steer_output o;
    (void)ms_steer_step(&s, &in, 0u, &o);
    return ms_q29_to_double(o.rear_authority);
}

int ms_aws_from_args(const char *strategy, const char *node_config, unsigned n_axles, bool angles_given,
                     ms_steer_params *par, int32_t *mdeg, bool *had_angles, char *err, size_t errlen)
{
    if (strategy && node_config)
        return ms_text_errf(err, errlen, "give --strategy or --node-config, not both (in the file: aws_strategy = %s)",
                            strategy);
    if (strategy) {
        ms_steer_params p = *par;
        if (ms_aws_preset(strategy, &p) != 0)
            return ms_text_errf(err, errlen, "--strategy = '%s' is not allowed (allowed: %s)", strategy,
                                ms_aws_preset_names());
        *par = p;
        return 0;
    }
    if (node_config) {
        ms_node_cfg ncfg = ms_node_cfg_default;   /* the bus settings mean nothing in-process */
        ms_steer_params p = *par;
        char why[1600];
        bool angles = false;
        int32_t m[2 * MS_MAX_AXLES];
        if (ms_nodecfg_load(node_config, n_axles, &p, &ncfg, m, &angles, why, sizeof why) != 0)
            return ms_text_errf(err, errlen, "--node-config: %s", why);
        if (angles && angles_given)
            return ms_text_errf(err, errlen, "--node-config %s (max_angles_mdeg) and --angles or --config both give "
                                "the maximum angles: give them once", node_config);
        *par = p;
        if (angles) {
            memcpy(mdeg, m, 2u * n_axles * sizeof *mdeg);
            if (had_angles)
                *had_angles = true;
        }
    }
    return 0;
}
