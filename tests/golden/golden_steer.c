/* golden_steer.c - the golden-vector generator (see golden_steer.h).
 *
 * Portable C11: integers only, no stdio, no malloc, no libm, so the same
 * file runs on the host (x86-64, -m32) and on a Cortex-M under QEMU.  Changing
 * anything here or in the core changes the table: regenerate it on purpose
 * with `build/tests/test_golden_steer --write` and say why in the commit.
 */
#include "golden_steer.h"

#include <stdbool.h>
#include <stdint.h>

#include "ms_steer.h"

#define N_CFG 7         /* the table before the steering strategies: its lines never change */
#define N_CFG_ALL 11    /* then the strategies: counter- to in-phase, locked, other fade speeds */
#define N_STEPS 220

typedef struct {
    uint32_t s;
} grng;

static uint32_t gnext(grng *r)
{
    uint32_t x = r->s;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    r->s = x;
    return x;
}

/* Uniform in [lo, hi] (modulo bias is irrelevant here, determinism is all). */
static int32_t grange(grng *r, int32_t lo, int32_t hi)
{
    return lo + (int32_t)(gnext(r) % (uint32_t)(hi - lo + 1));
}

/* ---- line buffer with integer formatting ------------------------------- */

typedef struct {
    char buf[640];
    unsigned n;
} line_t;

static void put_c(line_t *l, char c)
{
    if (l->n + 1u < sizeof l->buf)
        l->buf[l->n++] = c;
}

static void put_s(line_t *l, const char *s)
{
    while (*s)
        put_c(l, *s++);
}

static void put_u(line_t *l, uint32_t v)
{
    char tmp[10];
    int n = 0;
    do {
        tmp[n++] = (char)('0' + v % 10u);
        v /= 10u;
    } while (v);
    while (n)
        put_c(l, tmp[--n]);
}

static void put_i(line_t *l, int32_t v)
{
    if (v < 0) {
        put_c(l, '-');
        put_u(l, (uint32_t)0 - (uint32_t)v);  /* INT32_MIN safe */
    } else {
        put_u(l, (uint32_t)v);
    }
}

static void put_hex(line_t *l, uint32_t v)
{
    static const char hex[] = "0123456789abcdef";
    for (int i = 7; i >= 0; i--)
        put_c(l, hex[(v >> (4 * i)) & 0xFu]);
}

typedef struct {
    void (*emit)(void *ctx, const char *line);
    void *ctx;
    uint32_t hash;   /* FNV-1a 32 over every line and its '\n' */
    uint32_t lines;
} sink_t;

static void flush(sink_t *k, line_t *l)
{
    l->buf[l->n] = '\0';
    for (unsigned i = 0; i < l->n; i++) {
        k->hash ^= (uint8_t)l->buf[i];
        k->hash *= 16777619u;
    }
    k->hash ^= (uint8_t)'\n';
    k->hash *= 16777619u;
    k->lines++;
    k->emit(k->ctx, l->buf);
    l->n = 0;
}

/* ---- configurations ------------------------------------------------------- */

/* A random valid configuration (valid by construction; checked anyway). */
static void random_cfg(grng *r, ms_steer_cfg *c, ms_steer_params *p, unsigned n_axles)
{
    ms_steer_cfg z = { 0 };
    *c = z;
    c->n_axles = (uint8_t)n_axles;
    int32_t x = grange(r, 1000, 4000);
    unsigned steered = 0;
    for (unsigned a = 0; a < n_axles; a++) {
        ms_axle_cfg *ax = &c->axle[a];
        ax->x_mm = x;
        x -= grange(r, 800, 2500);
        ax->track_mm = grange(r, 1500, 3000);
        ax->steered = (gnext(r) % 5u) != 0u || (a + 1u == n_axles && steered == 0u);
        bool rear = n_axles > 1u && 2u * a >= n_axles;
        ax->low_speed_only = rear && (gnext(r) % 4u) != 0u;
        if (!ax->steered)
            continue;
        steered++;
        int32_t in_md = grange(r, 2000, 45000), out_md = grange(r, 500, in_md);
        int32_t sign = rear ? -1 : 1;
        ax->max_inner_rad = MS_Q29_MDEG(sign * in_md);
        ax->max_outer_rad = MS_Q29_MDEG(sign * out_md);
        for (unsigned w = 0; w < MS_WHEELS_PER_AXLE; w++) {
            int32_t mech_md = in_md + grange(r, 0, 5000);
            int32_t slew_mdps = grange(r, 5000, 120000);
            ax->wheel[w].mech_limit_rad = MS_Q29_MDEG(mech_md);
            ax->wheel[w].slew_limit_radps = (ms_q16_t)((MS_Q29_MDEG(slew_mdps) + 4096) / 8192);
        }
    }
    *p = ms_steer_params_default;
    p->step_us = (uint32_t)grange(r, 1000, 20000);
    p->demand_timeout_us = p->step_us * (uint32_t)grange(r, 2, 6);
    p->speed_timeout_us = p->step_us * (uint32_t)grange(r, 2, 6);
}

/* The strategy configurations (ids N_CFG..N_CFG_ALL-1), drawn after every
 * earlier one so the earlier lines stay as they were: the reference 8x8
 * counter- to in-phase (fade 20 -> 40 km/h, in phase 50 -> 70 km/h to a
 * quarter), a random 6-axle one with a random in-phase schedule, the
 * reference locked, a random 4-axle one fading from 5 to 15 km/h. */
static void strategy_cfg(grng *r, unsigned id, ms_steer_cfg *c, ms_steer_params *p)
{
    switch (id - N_CFG) {
    case 0:
        *c = ms_cfg_original;
        *p = ms_steer_params_default;
        p->aws_strategy = MS_AWS_PHASE;
        p->aws_inphase_start_mps = MS_Q16_KMH_MILLI(50000);
        p->aws_inphase_end_mps = MS_Q16_KMH_MILLI(70000);
        p->aws_inphase_gain = MS_Q29_ONE / 4;
        break;
    case 1: {
        random_cfg(r, c, p, 6);
        const int32_t s1 = grange(r, 5000, 30000), s2 = s1 + grange(r, 2000, 20000);
        const int32_t s3 = s2 + grange(r, 0, 10000), s4 = s3 + grange(r, 2000, 30000);
        p->aws_strategy = MS_AWS_PHASE;
        p->aws_fade_start_mps = MS_Q16_KMH_MILLI(s1);
        p->aws_fade_end_mps = MS_Q16_KMH_MILLI(s2);
        p->aws_hysteresis_mps = MS_Q16_KMH_MILLI(grange(r, 0, 4000));
        p->aws_inphase_start_mps = MS_Q16_KMH_MILLI(s3);
        p->aws_inphase_end_mps = MS_Q16_KMH_MILLI(s4);
        p->aws_inphase_gain = (ms_q29_t)((int64_t)MS_Q29_ONE * grange(r, 50, 1000) / 1000);
        break;
    }
    case 2:
        *c = ms_cfg_original;
        *p = ms_steer_params_default;
        p->aws_strategy = MS_AWS_LOCKED;
        break;
    default:
        random_cfg(r, c, p, 4);
        p->aws_fade_start_mps = MS_Q16_KMH_MILLI(5000);
        p->aws_fade_end_mps = MS_Q16_KMH_MILLI(15000);
        p->aws_hysteresis_mps = MS_Q16_KMH_MILLI(2000);
        break;
    }
}

static void emit_cfg(sink_t *k, line_t *l, unsigned id, const ms_steer_cfg *c, const ms_steer_params *p)
{
    put_s(l, "cfg ");
    put_u(l, id);
    put_s(l, " n=");
    put_u(l, c->n_axles);
    put_s(l, " step_us=");
    put_u(l, p->step_us);
    put_s(l, " dto=");
    put_u(l, p->demand_timeout_us);
    put_s(l, " sto=");
    put_u(l, p->speed_timeout_us);
    put_s(l, " vmax=");
    put_i(l, p->speed_max_mps);
    put_s(l, " fade=");
    put_i(l, p->aws_fade_start_mps);
    put_c(l, ',');
    put_i(l, p->aws_fade_end_mps);
    put_c(l, ',');
    put_i(l, p->aws_hysteresis_mps);
    if (p->aws_strategy != MS_AWS_FADE || p->aws_inphase_start_mps || p->aws_inphase_end_mps || p->aws_inphase_gain) {
        /* only the strategy configurations: the earlier lines keep their form */
        put_s(l, " aws=");
        put_u(l, (uint32_t)p->aws_strategy);
        put_c(l, ',');
        put_i(l, p->aws_inphase_start_mps);
        put_c(l, ',');
        put_i(l, p->aws_inphase_end_mps);
        put_c(l, ',');
        put_i(l, p->aws_inphase_gain);
    }
    for (unsigned a = 0; a < c->n_axles; a++) {
        const ms_axle_cfg *ax = &c->axle[a];
        put_s(l, " axle=");
        put_i(l, ax->x_mm);
        put_c(l, ',');
        put_i(l, ax->track_mm);
        put_c(l, ',');
        put_u(l, ax->steered ? 1u : 0u);
        put_c(l, ',');
        put_u(l, ax->low_speed_only ? 1u : 0u);
        put_c(l, ',');
        put_i(l, ax->max_inner_rad);
        put_c(l, ',');
        put_i(l, ax->max_outer_rad);
        for (unsigned w = 0; w < MS_WHEELS_PER_AXLE; w++) {
            put_c(l, ',');
            put_i(l, ax->wheel[w].mech_limit_rad);
        }
        for (unsigned w = 0; w < MS_WHEELS_PER_AXLE; w++) {
            put_c(l, ',');
            put_i(l, ax->wheel[w].slew_limit_radps);
        }
    }
    flush(k, l);
}

/* ---- input sequences ------------------------------------------------------ */

/* The scripted scenario of one configuration: ramps, jumps, speed sweeps
 * through the AWS band and beyond speed_max, dropouts and corrupt inputs,
 * both mappings and both demand kinds.  Phase boundaries by step index. */
static void make_input(grng *r, const ms_steer_cfg *c, const ms_steer_params *p, const ms_steer *s,
                       unsigned k, uint32_t now, ms_steer_input *in, int32_t *kmh_milli)
{
    unsigned phase = k / 20u;
    in->mapping = (phase & 1u) ? MS_MAP_ACKERMANN : MS_MAP_LINEAR;
    in->demand_kind = (phase % 3u == 2u) ? MS_DEMAND_ANGLE : MS_DEMAND_FRACTION;
    int32_t lim = in->demand_kind == MS_DEMAND_FRACTION ? MS_Q29_ONE : c->axle[ms_steer_ref_axle(s)].max_inner_rad;
    if (lim < 0)
        lim = -lim;
    /* demand: ramp in phases 0-3, random jumps later, full lock now and then */
    if (phase < 4u) {
        in->demand = (int32_t)((int64_t)lim * (int32_t)(k % 40u) / 20 - lim);
    } else if (gnext(r) % 8u == 0u) {
        int32_t permille = grange(r, -1000, 1000);
        if (gnext(r) % 6u == 0u)
            permille = (gnext(r) & 1u) ? 1000 : -1000;
        in->demand = (int32_t)((int64_t)lim * permille / 1000);
    }
    /* speed: up through the AWS band to beyond speed_max and back down */
    if (k < 120u)
        *kmh_milli += 1100;
    else
        *kmh_milli -= 1250;
    if (*kmh_milli < 0)
        *kmh_milli = 0;
    in->speed_valid = true;
    in->speed_mps = MS_Q16_KMH_MILLI(*kmh_milli);
    in->speed_time_us = now;
    in->demand_time_us = now - (uint32_t)grange(r, 0, (int32_t)p->step_us);
    /* faults */
    switch (k) {
    case 150u: case 151u: case 152u: case 153u: case 154u: case 155u: case 156u: case 157u:
        in->demand_time_us = now - 8u * p->step_us;  /* stale demand */
        break;
    case 170u: case 171u: case 172u:
        in->speed_valid = false;
        break;
    case 180u:
        in->demand = lim + 1;                           /* out of range */
        break;
    case 185u:
        in->mapping = (ms_mapping)3;                    /* corrupt mode */
        break;
    case 190u: case 191u:
        in->speed_time_us = now - p->speed_timeout_us - 1u;
        break;
    default:
        break;
    }
}

static void emit_step(sink_t *k, line_t *l, unsigned id, unsigned step, uint32_t now, const ms_steer_input *in,
                      const ms_steer_output *o, unsigned n_axles)
{
    put_s(l, "v ");
    put_u(l, id);
    put_c(l, ' ');
    put_u(l, step);
    put_c(l, ' ');
    put_u(l, now);
    if (!in) {
        put_s(l, " null");
    } else {
        put_c(l, ' ');
        put_u(l, (uint32_t)in->demand_kind);
        put_c(l, ' ');
        put_i(l, in->demand);
        put_c(l, ' ');
        put_u(l, in->demand_time_us);
        put_c(l, ' ');
        put_u(l, in->speed_valid ? 1u : 0u);
        put_c(l, ' ');
        put_i(l, in->speed_mps);
        put_c(l, ' ');
        put_u(l, in->speed_time_us);
        put_c(l, ' ');
        put_u(l, (uint32_t)in->mapping);
    }
    put_s(l, " : ");
    put_hex(l, o->status);
    put_c(l, ' ');
    put_i(l, o->rear_authority);
    for (unsigned a = 0; a < n_axles; a++) {
        put_c(l, ' ');
        put_i(l, o->angle_rad[a][MS_LEFT]);
        put_c(l, ' ');
        put_i(l, o->angle_rad[a][MS_RIGHT]);
    }
    flush(k, l);
}

/* The scenario loop, shared by the table and its replays: configurations
 * and inputs come from the PRNG in a fixed order, whoever consumes them. */
static void run_scenarios(const ms_golden_steer_visitor *v)
{
    grng r = { 0x5EEDu };
    for (unsigned id = 0; id < N_CFG_ALL; id++) {
        ms_steer_cfg c;
        ms_steer_params p;
        if (id >= N_CFG) {
            strategy_cfg(&r, id, &c, &p);
        } else if (id == 0u) {
            c = ms_cfg_original;
            p = ms_steer_params_default;
        } else {
            /* 1..6 axles, the last one with 6 */
            random_cfg(&r, &c, &p, id < 6u ? id : 6u);
        }
        ms_steer s;
        const bool ok = ms_steer_init(&s, &c, &p) == MS_STEER_OK;
        v->cfg(v->ctx, id, &c, &p, ok);
        if (!ok)
            continue;
        uint32_t now = gnext(&r);  /* arbitrary start: exercises clock wrap-around */
        int32_t kmh_milli = 0;
        ms_steer_input in = { MS_DEMAND_FRACTION, 0, now, true, 0, now, MS_MAP_LINEAR };
        for (unsigned step = 0; step < N_STEPS; step++) {
            now += p.step_us;
            make_input(&r, &c, &p, &s, step, now, &in, &kmh_milli);
            const ms_steer_input *pin = step == 186u ? (const ms_steer_input *)0 : &in;  /* in == NULL once */
            v->step(v->ctx, id, step, now, pin);
        }
    }
}

void ms_golden_steer_visit(const ms_golden_steer_visitor *v) { run_scenarios(v); }

/* The table: every configuration line, then each step of the core. */
typedef struct {
    sink_t k;
    line_t l;
    ms_steer s;
    unsigned n_axles;
} emitter;

static void emit_on_cfg(void *ctx, unsigned id, const ms_steer_cfg *c, const ms_steer_params *p, bool init_ok)
{
    emitter *e = ctx;
    emit_cfg(&e->k, &e->l, id, c, p);
    e->n_axles = c->n_axles;
    if (!init_ok || ms_steer_init(&e->s, c, p) != MS_STEER_OK) {
        put_s(&e->l, "error init failed cfg ");
        put_u(&e->l, id);
        flush(&e->k, &e->l);
    }
}

static void emit_on_step(void *ctx, unsigned id, unsigned step, uint32_t now, const ms_steer_input *in)
{
    emitter *e = ctx;
    ms_steer_output o;
    (void)ms_steer_step(&e->s, in, now, &o);
    emit_step(&e->k, &e->l, id, step, now, in, &o, e->n_axles);
}

void ms_golden_steer_emit(void (*emit_line)(void *ctx, const char *line), void *ctx)
{
    static emitter e;   /* about 1.3 KiB: off the (ECU's 4 KiB) stack */
    e.k = (sink_t){ emit_line, ctx, 2166136261u, 0u };
    e.l.n = 0;
    put_s(&e.l, "golden_steer v1");
    flush(&e.k, &e.l);
    const ms_golden_steer_visitor v = { emit_on_cfg, emit_on_step, &e };
    run_scenarios(&v);
    put_s(&e.l, "checksum ");
    put_hex(&e.l, e.k.hash);
    put_s(&e.l, " lines=");
    put_u(&e.l, e.k.lines);
    flush(&e.k, &e.l);
}
