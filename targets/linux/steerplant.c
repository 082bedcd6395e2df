/* steerplant - the vehicle end of a HIL bench: the vehicle model on a CAN bus.
 *
 * It plays a maneuver (the steady turn or the lane change of METHOD.md) with
 * the same maneuver code as steersim, but its steering provider sends the
 * driver demand and the vehicle speed as CAN frames and takes the wheel angles
 * from the wheel-command frames a steering node (build/steerd) sends back.
 *
 * Modes:
 *   lockstep  every provider call sends speed + demand and waits for that
 *             step's answer (steerd --trigger rx runs one core step per demand
 *             frame and ends each step's burst with its status frame), so the
 *             closed loop over CAN is deterministic and runs as fast as the bus
 *             and the two processes allow.
 *   realtime  provider calls are paced by the wall clock (CLOCK_MONOTONIC);
 *             steerd runs on its own fixed period and the plant applies the
 *             latest wheel commands received.
 *   local     no bus: the in-process core with every value passed through the
 *             bus encoding (demand, speed and wheel-angle quantisation), i.e.
 *             what an ideal bus would give; lockstep must equal it exactly.
 *
 * Fault injection on the demand frames (speed frames too with --fault-speed):
 * a share of frames dropped, sent with a corrupted CRC, sent with a repeated
 * alive counter or with the counter skipped ahead; from a given time, every
 * frame delayed by a fixed time; silence (nothing sent) for a time.  After a
 * faulted frame the next one is always clean, so each injected fault maps to
 * exactly one E2E event at the receiver (see docs/hil.md for the expected counts).
 */
#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "linux/ms_hal_linux.h"
#include "ms_cfgfile.h"
#include "ms_textfile.h"
#include "ms_dlc.h"
#include "ms_e2e.h"
#include "ms_proto.h"
#include "ms_report.h"
#include "ms_steer.h"
#include "ms_steer_provider.h"
#include "ms_tirfile.h"
#include "ms_turn.h"
#include "ms_vehfile.h"
#include "ms_vehicle.h"

typedef enum { MODE_LOCKSTEP, MODE_REALTIME, MODE_LOCAL } plant_mode;

/* Fault injection settings. */
typedef struct {
    double drop_share, corrupt_share, repeat_share, skip_share;  /* each in [0, 1], sum <= 1 */
    unsigned skip_by;             /* counter jump of a skip fault, 2..15 */
    double delay_at_s, delay_ms;  /* from delay_at_s on, every frame sent delay_ms late */
    double silence_at_s, silence_ms;
    bool speed_too;               /* also fault the speed frames */
    uint64_t seed;
} plant_faults;

/* What was injected (printed as inj_* lines). */
typedef struct {
    uint32_t sent, dropped, corrupted, repeated, skipped, delayed, silent;
    uint32_t gap_pending;         /* 1 while the last frame was dropped or corrupted: the
                                     receiver sees that gap only with the next frame */
} inj_counts;

#define PEND_MAX 512

typedef struct {
    ms_can_frame f;
    uint64_t due_us;              /* wall time (relative to the start) to send at */
} pending_frame;

typedef struct {
    plant_mode mode;
    ms_linux_can can;             /* the SocketCAN HAL (hal/linux) */
    ms_hal hal;
    bool open;
    uint8_t n_axles;
    uint32_t period_us;           /* provider period (the maneuver's steer_period_us) */
    uint32_t wait_ms;             /* lockstep: per-step answer timeout */
    plant_faults flt;
    uint64_t rng;
    /* transmit side */
    uint16_t seq;
    uint8_t ctr[2];               /* next alive counter: [0] demand, [1] speed */
    uint8_t last_ctr[2];
    bool last_faulted[2];
    bool have_last[2];
    inj_counts inj[2];
    pending_frame pend[PEND_MAX];
    unsigned n_pend;
    uint64_t t0_us;               /* realtime: monotonic time of maneuver t = 0 */
    /* receive side */
    ms_steer_output out;          /* the commands applied (held) */
    uint32_t wheel_frames, status_frames, answers, missed_answers, bad_frames, answer_mismatch;
    uint32_t safe_entries, safe_exits, status_last_state, fault_bits_seen;
    bool status_seen;
    uint32_t provider_calls;
    /* local mode */
    ms_steer core;
    int err_rc;
    char err[200];
} plant;

static uint64_t mono_us(void)
{
    uint64_t t = 0;
    (void)ms_linux_clock_now(NULL, &t);
    return t;
}

static void sleep_until_us(uint64_t t_us)
{
    /* A signal ends the HAL's sleep early: sleep again until the time has come. */
    while (mono_us() < t_us)
        if (ms_linux_clock_sleep_until(NULL, t_us) != MS_HAL_OK) break;
}

/* splitmix64: a fixed, documented generator so a seed gives the same faults anywhere. */
static double rng_uniform(plant *p)
{
    uint64_t z = (p->rng += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return (double)(z >> 11) * (1.0 / 9007199254740992.0);
}

static int open_can(plant *p, const char *ifname)
{
    ms_hal_status st = ms_linux_can_open(&p->can, ifname);
    if (st != MS_HAL_OK) {
        snprintf(p->err, sizeof p->err, "interface '%s': %s: %s%s", ifname, p->can.last_call ? p->can.last_call : "open",
                 strerror(p->can.last_errno),
                 st == MS_HAL_ENOTSUP ? " (this kernel has no SocketCAN: see docs/hil.md)" : "");
        return -1;
    }
    p->hal = ms_linux_hal(&p->can);
    p->open = true;
    /* Only what steerd sends: wheel commands, status, heartbeat. */
    uint32_t ids[MS_MAX_AXLES + 2];
    size_t n = 0;
    for (uint32_t a = 0; a < MS_MAX_AXLES; a++) ids[n++] = MS_ID_WHEEL_BASE + a;
    ids[n++] = MS_ID_STATUS;
    ids[n++] = MS_ID_HEARTBEAT;
    st = ms_hal_can_set_filters(&p->hal, ids, n);
    if (st != MS_HAL_OK && st != MS_HAL_ENOTSUP) {
        snprintf(p->err, sizeof p->err, "receive filters on '%s': %s", ifname, strerror(p->can.last_errno));
        return -1;
    }
    return 0;
}

static int send_frame(plant *p, const ms_can_frame *f)
{
    /* The HAL retries a full queue briefly; a bench keeps trying a while longer
     * (a frame the plant meant to send is never dropped silently). */
    ms_hal_status st = MS_HAL_EBUSY;
    for (int tries = 0; tries < 100 && st == MS_HAL_EBUSY; tries++) {
        st = ms_hal_can_send(&p->hal, f);
        if (st == MS_HAL_EBUSY) sleep_until_us(mono_us() + 200u);
    }
    if (st == MS_HAL_OK) return 0;
    snprintf(p->err, sizeof p->err, "CAN send of id 0x%03x: %s (%s)", (unsigned)f->id,
             p->can.last_call ? p->can.last_call : "send", strerror(p->can.last_errno));
    return -1;
}

/* Queue a frame (realtime, delayed) or send it now. */
static int emit(plant *p, const ms_can_frame *f, uint64_t due_us)
{
    if (p->mode == MODE_REALTIME && due_us > 0) {
        if (p->n_pend >= PEND_MAX) {
            snprintf(p->err, sizeof p->err, "delay queue full (%d frames): use a shorter --delay-ms", PEND_MAX);
            return -1;
        }
        p->pend[p->n_pend++] = (pending_frame){ .f = *f, .due_us = due_us };
        return 0;
    }
    return send_frame(p, f);
}

static int flush_due(plant *p, uint64_t now_rel_us)
{
    unsigned k = 0;
    for (unsigned i = 0; i < p->n_pend; i++) {
        if (p->pend[i].due_us <= now_rel_us) {
            if (send_frame(p, &p->pend[i].f) != 0) return -1;
        } else {
            p->pend[k++] = p->pend[i];
        }
    }
    p->n_pend = k;
    return 0;
}

/* Apply the fault plan to one protected frame of stream s (0 demand, 1 speed)
 * about to be sent at maneuver time t_s; returns false when it is dropped. */
static bool fault_frame(plant *p, int s, ms_can_frame *f, uint16_t data_id, double t_s, bool *silent)
{
    const plant_faults *fl = &p->flt;
    inj_counts *ic = &p->inj[s];
    *silent = false;
    if (fl->silence_ms > 0 && t_s >= fl->silence_at_s && t_s < fl->silence_at_s + fl->silence_ms / 1000.0) {
        ic->silent++;
        *silent = true;
        return false;
    }
    uint8_t c = p->ctr[s];
    bool may_fault = (s == 0 || fl->speed_too) && !p->last_faulted[s] && p->have_last[s];
    double u = rng_uniform(p);  /* drawn for every frame: the plan does not depend on the mode */
    enum { F_NONE, F_DROP, F_CRC, F_REPEAT, F_SKIP } kind = F_NONE;
    if (may_fault) {
        double acc = fl->drop_share;
        if (u < acc) kind = F_DROP;
        else if (u < (acc += fl->corrupt_share)) kind = F_CRC;
        else if (u < (acc += fl->repeat_share)) kind = F_REPEAT;
        else if (u < (acc += fl->skip_share)) kind = F_SKIP;
    }
    p->last_faulted[s] = kind != F_NONE;
    ic->gap_pending = kind == F_DROP || kind == F_CRC;
    switch (kind) {
    case F_DROP:
        /* The counter value is consumed: the receiver sees a gap of one. */
        ic->dropped++;
        p->ctr[s] = (uint8_t)((c + 1u) % MS_E2E_COUNTER_MOD);
        return false;
    case F_CRC:
        ms_e2e_protect(data_id, f->data, f->len, c);
        f->data[0] ^= 0x5Au;
        ic->corrupted++;
        p->ctr[s] = (uint8_t)((c + 1u) % MS_E2E_COUNTER_MOD);
        break;
    case F_REPEAT:
        /* The previous frame's counter again; the next frame continues from c. */
        ms_e2e_protect(data_id, f->data, f->len, p->last_ctr[s]);
        ic->repeated++;
        break;
    case F_SKIP:
        c = (uint8_t)((c + fl->skip_by - 1u) % MS_E2E_COUNTER_MOD);
        ms_e2e_protect(data_id, f->data, f->len, c);
        ic->skipped++;
        p->last_ctr[s] = c;
        p->ctr[s] = (uint8_t)((c + 1u) % MS_E2E_COUNTER_MOD);
        break;
    default:
        ms_e2e_protect(data_id, f->data, f->len, c);
        p->last_ctr[s] = c;
        p->ctr[s] = (uint8_t)((c + 1u) % MS_E2E_COUNTER_MOD);
        break;
    }
    p->have_last[s] = true;
    return true;
}

/* Take one frame from steerd into the plant's view; *step_done on a status frame. */
static void take_frame(plant *p, const ms_can_frame *fp, bool *step_done, uint8_t *got_mask,
                       ms_steer_output *next, uint16_t *status_seq, uint8_t *wheel_ctr_ok_mask, uint8_t want_ctr)
{
    ms_can_frame f = *fp;
    if (f.flags & (MS_CAN_FLAG_EXTENDED | MS_CAN_FLAG_RTR | MS_CAN_FLAG_ERROR)) {
        p->bad_frames++;
        return;
    }
    if (f.id >= MS_ID_WHEEL_BASE && f.id < MS_ID_WHEEL_BASE + MS_MAX_AXLES) {
        uint8_t axle;
        ms_msg_wheel w;
        if (ms_proto_decode_wheel(&f, &axle, &w) != MS_PROTO_OK || axle >= p->n_axles ||
            ms_e2e_crc(ms_proto_msgs[MS_MSG_WHEEL_1 + axle].data_id, f.data, f.len) != f.data[0]) {
            p->bad_frames++;
            return;
        }
        p->wheel_frames++;
        next->angle_rad[axle][MS_LEFT] = w.angle_rad[MS_LEFT];
        next->angle_rad[axle][MS_RIGHT] = w.angle_rad[MS_RIGHT];
        *got_mask = (uint8_t)(*got_mask | (1u << axle));
        if (w.demand_counter == want_ctr) *wheel_ctr_ok_mask = (uint8_t)(*wheel_ctr_ok_mask | (1u << axle));
    } else if (f.id == MS_ID_STATUS) {
        ms_msg_status st;
        if (ms_proto_decode_status(&f, &st) != MS_PROTO_OK) {
            p->bad_frames++;
            return;
        }
        p->status_frames++;
        p->fault_bits_seen |= st.faults;
        bool safe = st.state == MS_NODE_SAFE, was = p->status_seen && p->status_last_state == MS_NODE_SAFE;
        if (safe && !was) p->safe_entries++;
        if (!safe && was) p->safe_exits++;
        p->status_last_state = st.state;
        p->status_seen = true;
        next->status = st.core_status;
        *status_seq = st.demand_seq;
        *step_done = true;
    }
}

/* The CAN steering provider (lockstep and realtime) and the local one. */
static int plant_provider(void *ctx, const ms_steer_input *in, uint32_t now_us, ms_steer_output *out)
{
    plant *p = ctx;
    double t_s = now_us / 1e6;
    p->provider_calls++;
    ms_msg_demand dm = { .kind = in->demand_kind, .mapping = in->mapping, .demand = in->demand, .seq = p->seq };
    ms_msg_speed sp = { .valid = in->speed_valid, .speed_mps = in->speed_mps, .seq = p->seq };
    ms_can_frame fd, fs;
    if (ms_proto_encode_demand(&dm, 0, &fd) != MS_PROTO_OK || ms_proto_encode_speed(&sp, 0, &fs) != MS_PROTO_OK) {
        snprintf(p->err, sizeof p->err, "demand %ld or speed %ld (raw fixed point) outside the protocol's range",
                 (long)in->demand, (long)in->speed_mps);
        return p->err_rc = 3;
    }

    if (p->mode == MODE_LOCAL) {
        ms_msg_demand d2;
        ms_msg_speed s2;
        ms_can_frame q = fd;
        ms_e2e_protect(ms_proto_msgs[MS_MSG_DEMAND].data_id, q.data, q.len, 0);
        if (ms_proto_decode_demand(&q, &d2) != MS_PROTO_OK) return p->err_rc = 3;
        q = fs;
        ms_e2e_protect(ms_proto_msgs[MS_MSG_SPEED].data_id, q.data, q.len, 0);
        if (ms_proto_decode_speed(&q, &s2) != MS_PROTO_OK) return p->err_rc = 3;
        ms_steer_input li = *in;
        li.demand = d2.demand;
        li.demand_kind = d2.kind;
        li.mapping = d2.mapping;
        li.speed_valid = s2.valid;
        li.speed_mps = s2.speed_mps;
        ms_steer_step(&p->core, &li, now_us, out);
        for (unsigned a = 0; a < MS_MAX_AXLES; a++)
            for (unsigned s = 0; s < MS_WHEELS_PER_AXLE; s++)
                out->angle_rad[a][s] = ms_proto_wheel_angle_on_bus(out->angle_rad[a][s]);
        p->seq++;
        return 0;
    }

    uint64_t due = 0;
    if (p->mode == MODE_REALTIME) {
        sleep_until_us(p->t0_us + now_us);
        if (p->flt.delay_ms > 0 && t_s >= p->flt.delay_at_s)
            due = now_us + (uint64_t)(p->flt.delay_ms * 1000.0);
        if (flush_due(p, now_us) != 0) return p->err_rc = 4;
    }
    /* Speed first: the demand frame triggers steerd's step in lockstep. */
    bool silent_s, silent_d;
    bool send_s = fault_frame(p, 1, &fs, ms_proto_msgs[MS_MSG_SPEED].data_id, t_s, &silent_s);
    bool send_d = fault_frame(p, 0, &fd, ms_proto_msgs[MS_MSG_DEMAND].data_id, t_s, &silent_d);
    uint8_t want_ctr = ms_e2e_counter_of(fd.data);
    if (send_s) {
        if (emit(p, &fs, due) != 0) return p->err_rc = 4;
        p->inj[1].sent++;
        if (due) p->inj[1].delayed++;
    }
    if (send_d) {
        if (emit(p, &fd, due) != 0) return p->err_rc = 4;
        p->inj[0].sent++;
        if (due) p->inj[0].delayed++;
    }
    uint16_t seq_sent = p->seq++;

    ms_steer_output next = p->out;
    bool step_done = false;
    uint8_t got = 0, ctr_ok = 0;
    uint16_t status_seq = 0;
    if (p->mode == MODE_LOCKSTEP && send_d) {
        /* Wait for this step's burst (wheel frames, then the status frame). */
        uint64_t deadline = mono_us() + (uint64_t)p->wait_ms * 1000u;
        while (!step_done) {
            ms_can_frame rf;
            ms_hal_status rs = ms_hal_can_recv(&p->hal, &rf);
            if (rs == MS_HAL_OK) {
                take_frame(p, &rf, &step_done, &got, &next, &status_seq, &ctr_ok, want_ctr);
                continue;
            }
            if (rs != MS_HAL_EMPTY) {
                snprintf(p->err, sizeof p->err, "CAN receive: %s (%s)", p->can.last_call ? p->can.last_call : "recv",
                         strerror(p->can.last_errno));
                return p->err_rc = 4;
            }
            if (mono_us() >= deadline) break;
            bool readable = false;
            (void)ms_linux_can_wait(&p->can, deadline, &readable);
        }
        if (!step_done) {
            p->missed_answers++;
            snprintf(p->err, sizeof p->err,
                     "no answer from the steering node within %u ms at t=%.3f s (step %u): is steerd "
                     "running with --trigger rx on this interface?", p->wait_ms, t_s, (unsigned)seq_sent);
            return p->err_rc = 5;
        }
        p->answers++;
        uint8_t all = (uint8_t)((1u << p->n_axles) - 1u);
        bool clean = !p->last_faulted[0] && !p->last_faulted[1];
        if (got != all || (clean && (ctr_ok != all || status_seq != seq_sent))) p->answer_mismatch++;
    } else if (p->mode == MODE_REALTIME) {
        /* Apply whatever steerd sent since the last call (latest per axle). */
        ms_can_frame rf;
        while (ms_hal_can_recv(&p->hal, &rf) == MS_HAL_OK)
            take_frame(p, &rf, &step_done, &got, &next, &status_seq, &ctr_ok, want_ctr);
    }
    p->out = next;
    *out = p->out;
    return 0;
}

/* ---- command line ------------------------------------------------------- */

static void usage(FILE *o)
{
    fprintf(o,
        "usage: steerplant turn|dlc|slc [options]\n"
        "The vehicle model on a CAN bus: plays the maneuver, sends demand + speed frames,\n"
        "applies the wheel-command frames of the steering node (build/steerd).\n"
        "  --can IFNAME         SocketCAN interface (default vcan0; as steerd's --can)\n"
        "  --mode M             lockstep (default; steerd --trigger rx), realtime, local\n"
        "  --wait-ms N          lockstep: answer timeout per step, 1..60000 (default 2000)\n"
        "maneuver options (as steersim's):\n"
        "  --angles L1,..,Rn    maximum wheel angles, deg, thesis signs (default as steersim;\n"
        "                       give steerd the same configuration)\n"
        "  --config FILE        maximum wheel angles from a steering-configuration file\n"
        "                       (steeropt's best.cfg, sim/ms_cfgfile.h; as steersim and\n"
        "                       steerd --config); instead of --angles\n"
        "  --speed KMH          target speed (turn default 10, lane change 80)\n"
        "  --duration S         simulated time (turn 50, lane change 20)\n"
        "  --window S           turn: analysis window start (default 25)\n"
        "  --allow-unsteady     turn: print the figures even when the window is not steady\n"
        "  --ramp S             turn: steering ramp time (default 10)\n"
        "  --params a1,..,d2    lane change: eq. 5.1 parameters (default: steersim's)\n"
        "  --start M            lane change: course start ahead of the initial CoG (default 42)\n"
        "  --dt S               model step\n"
        "  --vehicle FILE       vehicle file (default: the built-in reference 8x8)\n"
        "  --tire FILE          PAC2002 .tir file (overrides the vehicle file's)\n"
        "  --steer-period-ms MS steering period (default 10; steerd --period-us must match)\n"
        "faults (on the demand frames; --fault-speed also on the speed frames):\n"
        "  --drop-share P       drop a share P of the frames, 0..1\n"
        "  --corrupt-share P    send a share P with a corrupted CRC\n"
        "  --repeat-share P     send a share P with the previous alive counter\n"
        "  --skip-share P       send a share P with the counter skipped ahead by --skip-by\n"
        "  --skip-by K          counter jump of a skip, 2..15 (default 5: beyond steerd's max_delta)\n"
        "  --delay-at S --delay-ms D       realtime: from S s on, send every frame D ms late\n"
        "  --silence-at S --silence-ms D   send nothing for D ms from S s on\n"
        "  --seed N             fault plan seed (default 1); a faulted frame is always followed\n"
        "                       by a clean one, so each fault is one event at the receiver\n"
        "Prints the maneuver report of steersim (key=value) plus plant_* and inj_* lines.\n");
}

/* The options that take a value (the chain in main): a last argument that is
 * one of them lacks its value, any other is unknown. */
static bool takes_value(const char *a)
{
    static const char *const opts[] = {
        "--can", "--mode", "--wait-ms", "--angles", "--config", "--params", "--speed", "--duration", "--window",
        "--ramp", "--start", "--vehicle", "--tire", "--steer-period-ms", "--dt", "--drop-share",
        "--corrupt-share", "--repeat-share", "--skip-share", "--skip-by", "--delay-at", "--delay-ms",
        "--silence-at", "--silence-ms", "--seed",
    };
    for (size_t k = 0; k < sizeof opts / sizeof opts[0]; k++)
        if (!strcmp(a, opts[k])) return true;
    return false;
}

static int bad_value(const char *opt, const char *v, const char *allowed)
{
    fprintf(stderr, "steerplant: %s '%s': allowed %s\n", opt, v, allowed);
    return 2;
}

static bool parse_double(const char *v, double lo, double hi, double *out)
{
    double x = 0.0;
    if (ms_text_number(v, &x) != 0 || x < lo || x > hi) return false;   /* decimal only, finite */
    *out = x;
    return true;
}

/* A comma-separated list of at most max numbers, read whole (sim/ms_textfile). */
static int parse_list(const char *v, double *out, int max)
{
    return ms_text_numbers(v, out, max);
}

int main(int argc, char **argv)
{
    if (argc < 2) { usage(stderr); return 2; }
    char aerr[600];
    if (ms_text_args_ok(argc, argv, aerr, sizeof aerr) != 0) {
        fprintf(stderr, "steerplant: %s\n", aerr);
        return 2;
    }
    if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) { usage(stdout); return 0; }
    const char *cmd = argv[1];
    bool is_turn = !strcmp(cmd, "turn"), is_dlc = !strcmp(cmd, "dlc"), is_slc = !strcmp(cmd, "slc");
    if (!is_turn && !is_dlc && !is_slc)
    {
        fprintf(stderr, "steerplant: unknown command '%s' (allowed: turn, dlc, slc; see --help)\n", cmd);
        return 2;
    }

    static plant p;  /* large (delay queue); one per process */
    memset(&p, 0, sizeof p);
    p.mode = MODE_LOCKSTEP;
    p.wait_ms = 2000;
    p.flt.skip_by = 5;
    p.flt.seed = 1;
    const char *ifname = "vcan0";
    double speed_kmh = is_turn ? 10.0 : MS_DLC_SPEED_KMH, duration = -1, wstart = -1, ramp = -1;
    int32_t angles[2 * MS_MAX_AXLES];
    double start_m = -1, dt = -1, steer_period_ms = -1;
    const char *vehfile = NULL, *tirfile = NULL, *config = NULL;
    bool have_angles_opt = false;
    bool allow_unsteady = false;
    int n_angles = 0;
    double lane[MS_LANE_N_PARAMS];
    int n_lane = 0;

    for (int i = 2; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "--help")) { usage(stdout); return 0; }
        if (!strcmp(a, "--fault-speed")) { p.flt.speed_too = true; continue; }
        if (!strcmp(a, "--allow-unsteady")) { allow_unsteady = true; continue; }
        if (i + 1 >= argc) {
            if (takes_value(a)) fprintf(stderr, "steerplant: %s needs a value\n", a);
            else fprintf(stderr, "steerplant: unknown option '%s' (see --help)\n", a);
            return 2;
        }
        const char *v = argv[++i];
        double x;
        if (!strcmp(a, "--can")) ifname = v;
        else if (!strcmp(a, "--mode")) {
            if (!strcmp(v, "lockstep")) p.mode = MODE_LOCKSTEP;
            else if (!strcmp(v, "realtime")) p.mode = MODE_REALTIME;
            else if (!strcmp(v, "local")) p.mode = MODE_LOCAL;
            else return bad_value(a, v, "lockstep, realtime, local");
        } else if (!strcmp(a, "--wait-ms")) {
            if (!parse_double(v, 1, 60000, &x)) return bad_value(a, v, "1..60000");
            p.wait_ms = (uint32_t)x;
        } else if (!strcmp(a, "--angles")) {
            double t[2 * MS_MAX_AXLES + 1];
            n_angles = parse_list(v, t, 2 * MS_MAX_AXLES);
            if (n_angles < 4 || n_angles % 2) return bad_value(a, v, "2*n_axles comma-separated degrees, L1..Ln,R1..Rn");
            for (int k = 0; k < n_angles; k++) {
                if (fabs(t[k]) > 89.0) return bad_value(a, v, "angles within -89 .. 89 deg");
                angles[k] = (int32_t)lrint(t[k] * 1000.0);
            }
            have_angles_opt = true;
        } else if (!strcmp(a, "--config")) {
            config = v;
        } else if (!strcmp(a, "--params")) {
            n_lane = parse_list(v, lane, MS_LANE_N_PARAMS);
            if (n_lane != MS_LANE_N_PARAMS && !(is_slc && n_lane == 4))
                return bad_value(a, v, "8 comma-separated numbers a1,b1,c1,d1,a2,b2,c2,d2 (slc: 4)");
            for (int k = n_lane; k < MS_LANE_N_PARAMS; k++) lane[k] = 0;
        } else if (!strcmp(a, "--speed")) {
            if (!parse_double(v, 1.8, 120, &speed_kmh)) return bad_value(a, v, "1.8 .. 120 km/h");
        } else if (!strcmp(a, "--duration")) {
            if (!parse_double(v, 1e-3, 600, &duration)) return bad_value(a, v, "0.001 .. 600 s");
        } else if (!strcmp(a, "--window")) {
            if (!parse_double(v, 0, 600, &wstart)) return bad_value(a, v, "0 .. 600 s");
        } else if (!strcmp(a, "--ramp")) {
            if (!parse_double(v, 0, 600, &ramp)) return bad_value(a, v, "0 .. 600 s");
        } else if (!strcmp(a, "--start")) {
            if (!parse_double(v, 0, 1000, &start_m)) return bad_value(a, v, "0 .. 1000 m");
        } else if (!strcmp(a, "--vehicle")) {
            vehfile = v;
        } else if (!strcmp(a, "--tire")) {
            tirfile = v;
        } else if (!strcmp(a, "--steer-period-ms")) {
            if (!parse_double(v, 1, 100, &steer_period_ms) || steer_period_ms != floor(steer_period_ms))
                return bad_value(a, v, "a whole number of ms in 1 .. 100 (give steerd the same --period-us)");
        } else if (!strcmp(a, "--dt")) {
            if (!parse_double(v, 1e-5, 0.01, &dt)) return bad_value(a, v, "1e-5 .. 0.01 s");
        } else if (!strcmp(a, "--drop-share")) {
            if (!parse_double(v, 0, 1, &p.flt.drop_share)) return bad_value(a, v, "0..1");
        } else if (!strcmp(a, "--corrupt-share")) {
            if (!parse_double(v, 0, 1, &p.flt.corrupt_share)) return bad_value(a, v, "0..1");
        } else if (!strcmp(a, "--repeat-share")) {
            if (!parse_double(v, 0, 1, &p.flt.repeat_share)) return bad_value(a, v, "0..1");
        } else if (!strcmp(a, "--skip-share")) {
            if (!parse_double(v, 0, 1, &p.flt.skip_share)) return bad_value(a, v, "0..1");
        } else if (!strcmp(a, "--skip-by")) {
            if (!parse_double(v, 2, 15, &x) || x != floor(x)) return bad_value(a, v, "2..15");
            p.flt.skip_by = (unsigned)x;
        } else if (!strcmp(a, "--delay-at")) {
            if (!parse_double(v, 0, 3600, &p.flt.delay_at_s)) return bad_value(a, v, "0..3600");
        } else if (!strcmp(a, "--delay-ms")) {
            if (!parse_double(v, 0, 2000, &p.flt.delay_ms)) return bad_value(a, v, "0..2000");
        } else if (!strcmp(a, "--silence-at")) {
            if (!parse_double(v, 0, 3600, &p.flt.silence_at_s)) return bad_value(a, v, "0..3600");
        } else if (!strcmp(a, "--silence-ms")) {
            if (!parse_double(v, 0, 600000, &p.flt.silence_ms)) return bad_value(a, v, "0..600000");
        } else if (!strcmp(a, "--seed")) {
            uint64_t seed = 0;
            if (ms_text_uint(v, 0, UINT64_MAX, &seed) != 0) return bad_value(a, v, "a non-negative integer");
            p.flt.seed = seed;
        } else {
            fprintf(stderr, "steerplant: unknown option '%s' (see --help)\n", a);
            return 2;
        }
    }
    double share = p.flt.drop_share + p.flt.corrupt_share + p.flt.repeat_share + p.flt.skip_share;
    if (share > 1.0) {
        fprintf(stderr, "steerplant: the fault shares add up to %.3f: allowed at most 1\n", share);
        return 2;
    }
    if (p.flt.delay_ms > 0 && p.mode != MODE_REALTIME) {
        fprintf(stderr, "steerplant: --delay-ms needs --mode realtime (a delay means nothing in lockstep)\n");
        return 2;
    }
    p.rng = p.flt.seed;
    if (config && have_angles_opt) {
        fprintf(stderr, "steerplant: give --angles or --config, not both\n");
        return 2;
    }

    static ms_vehicle_params vparams;
    vparams = ms_vehicle_ref8x8;
    char verr[256];
    if (vehfile && ms_vehfile_load(vehfile, &vparams, verr, sizeof verr) != 0) {
        fprintf(stderr, "steerplant: --vehicle: %s\n", verr);
        return 2;
    }
    if (tirfile && ms_tirfile_load(tirfile, &vparams.tire, verr, sizeof verr) != 0) {
        fprintf(stderr, "steerplant: --tire: %s\n", verr);
        return 2;
    }
    const ms_vehicle_params *vp = &vparams;
    p.n_axles = vp->n_axles;
    if (config) {
        ms_maxangles ma;
        char cerr[512];
        if (ms_cfgfile_load(config, &ma, cerr, sizeof cerr) != 0) {
            fprintf(stderr, "steerplant: --config: %s\n", cerr);
            return 2;
        }
        if (ma.n_axles != vp->n_axles) {
            fprintf(stderr, "steerplant: --config %s has %u axles, the vehicle %u\n", config,
                    (unsigned)ma.n_axles, (unsigned)vp->n_axles);
            return 2;
        }
        n_angles = 2 * ma.n_axles;
        memcpy(angles, ma.thesis_mdeg, (size_t)n_angles * sizeof angles[0]);
    }
    if (n_angles && n_angles != 2 * vp->n_axles) {
        fprintf(stderr, "steerplant: --angles has %d values: allowed exactly %u (L1..Ln, R1..Rn)\n",
                n_angles, 2u * vp->n_axles);
        return 2;
    }

    if (!n_angles && vp->n_axles != 4) {
        fprintf(stderr, "steerplant: the vehicle has %u axles: give --angles (%u values) or --config\n",
                (unsigned)vp->n_axles, 2u * vp->n_axles);
        return 2;
    }
    /* The steering configuration: only the local mode steers with it; over CAN
     * steerd has its own (give it the same --angles or --config). */
    ms_steer_cfg cfg;
    ms_cfg_result cres;
    const int32_t *mdeg =
        n_angles ? angles : (is_turn ? ms_maxangles_original.thesis_mdeg : ms_dlc_default_angles_mdeg);
    if (ms_turn_steer_cfg(vp, mdeg, &cfg, &cres) != MS_CFG_OK) {
        fprintf(stderr, "steerplant: %s: %s (%s)\n", config ? "--config" : "--angles",
                ms_config_error_name(cres.code), cres.field);
        return 2;
    }

    if (p.mode == MODE_LOCAL) {
        /* as steersim's in-process core (timeouts follow a long period) */
        const ms_steer_params par = ms_steer_provider_params(
            steer_period_ms > 0 ? (uint32_t)steer_period_ms * 1000u : ms_steer_params_default.step_us);
        if (ms_steer_init(&p.core, &cfg, &par) != MS_STEER_OK) {
            fprintf(stderr, "steerplant: the steering core rejected the configuration\n");
            return 2;
        }
    } else {
        if (open_can(&p, ifname) != 0) {
            fprintf(stderr, "steerplant: %s\n", p.err);
            return 1;
        }
    }
    p.t0_us = mono_us() + 20000u;  /* a little head start for the first frame */
    uint64_t wall0 = mono_us();

    int rc;
    if (is_turn) {
        ms_turn_opts o;
        ms_turn_opts_default(&o);
        o.speed_mps = speed_kmh / 3.6;
        if (duration > 0) o.duration_s = duration;
        if (wstart >= 0) o.window_start_s = wstart;
        if (ramp >= 0) o.ramp_s = ramp;
        if (dt > 0) o.dt_s = dt;
        if (steer_period_ms > 0) o.steer_period_us = (uint32_t)steer_period_ms * 1000u;
        p.period_us = o.steer_period_us;
        ms_turn_result res;
        ms_turn_status st = ms_turn_run(vp, &o, plant_provider, &p, NULL, &res);
        if (st == MS_TURN_E_OPTS) {
            fprintf(stderr, "steerplant turn: %s (%s)\n", ms_turn_status_name(st), res.field ? res.field : "-");
            rc = 2;
        } else {
            if (st != MS_TURN_OK)
                fprintf(stderr, "steerplant turn: %s (%s)\n", ms_turn_status_name(st), res.field ? res.field : "-");
            rc = st == MS_TURN_OK ? ms_report_turn(stdout, "steerplant turn", &o, &res, allow_unsteady) : 1;
        }
    } else {
        ms_dlc_opts o;
        ms_dlc_opts_default(&o);
        o.single = is_slc;
        o.speed_mps = speed_kmh / 3.6;
        if (duration > 0) o.duration_s = duration;
        if (start_m >= 0) o.course_start_m = start_m;
        if (dt > 0) o.dt_s = dt;
        if (steer_period_ms > 0) o.steer_period_us = (uint32_t)steer_period_ms * 1000u;
        p.period_us = o.steer_period_us;
        ms_lane_params lp;
        if (n_lane) ms_lane_params_from_array(&lp, lane);
        else lp = is_slc ? ms_lane_params_example_single : ms_lane_params_example;  /* steersim's */
        ms_lane_check why;
        if (!ms_lane_params_validate(&lp, o.single, &why)) {
            fprintf(stderr, "steerplant %s: --params: %s: %s\n", cmd, ms_lane_param_name(why.param), why.rule);
            return 2;
        }
        ms_dlc_result res;
        ms_dlc_status st = ms_dlc_run(vp, &o, &lp, &cfg, plant_provider, &p, NULL, &res);
        if (st == MS_DLC_E_OPTS || st == MS_DLC_E_PARAMS || st == MS_DLC_E_CONFIG || st == MS_DLC_E_COURSE) {
            fprintf(stderr, "steerplant %s: %s: %s: %s\n", cmd, ms_dlc_status_name(st), res.field ? res.field : "-",
                    res.rule ? res.rule : "-");
            rc = 2;
        } else {
            if (st != MS_DLC_OK)
                fprintf(stderr, "steerplant %s: %s at t = %.3f s (figures below cover the part simulated)\n", cmd,
                        ms_dlc_status_name(st), res.simulated_s);
            ms_report_dlc(stdout, &o, &lp, &res);
            rc = st == MS_DLC_OK ? 0 : 1;
        }
    }
    if (p.err_rc) fprintf(stderr, "steerplant: %s\n", p.err);

    double wall_s = (double)(mono_us() - wall0) / 1e6;
    printf("\n");
    static const char *const mode_name[] = { "lockstep", "realtime", "local" };
    printf("plant_mode=%s\n", mode_name[p.mode]);
    printf("plant_provider_calls=%lu\n", (unsigned long)p.provider_calls);
    /* Wall time of the maneuver (model + bus round trips); a figure for make bench. */
    printf("plant_wall_s=%.3f\n", wall_s);
    printf("plant_steps_per_s=%.0f\n", wall_s > 0 ? p.provider_calls / wall_s : 0.0);
    printf("plant_answers=%lu\n", (unsigned long)p.answers);
    printf("plant_missed_answers=%lu\n", (unsigned long)p.missed_answers);
    printf("plant_answer_mismatch=%lu\n", (unsigned long)p.answer_mismatch);
    printf("plant_wheel_frames=%lu\n", (unsigned long)p.wheel_frames);
    printf("plant_status_frames=%lu\n", (unsigned long)p.status_frames);
    printf("plant_bad_frames=%lu\n", (unsigned long)p.bad_frames);
    printf("plant_safe_entries=%lu\n", (unsigned long)p.safe_entries);
    printf("plant_safe_exits=%lu\n", (unsigned long)p.safe_exits);
    printf("plant_final_state=%lu\n", (unsigned long)p.status_last_state);
    printf("plant_fault_bits_seen=0x%03lx\n", (unsigned long)p.fault_bits_seen);
    static const char *const sname[2] = { "demand", "speed" };
    for (int s = 0; s < 2; s++) {
        const inj_counts *c = &p.inj[s];
        printf("inj_%s_sent=%lu\n", sname[s], (unsigned long)c->sent);
        printf("inj_%s_dropped=%lu\n", sname[s], (unsigned long)c->dropped);
        printf("inj_%s_corrupted=%lu\n", sname[s], (unsigned long)c->corrupted);
        printf("inj_%s_repeated=%lu\n", sname[s], (unsigned long)c->repeated);
        printf("inj_%s_skipped=%lu\n", sname[s], (unsigned long)c->skipped);
        printf("inj_%s_delayed=%lu\n", sname[s], (unsigned long)c->delayed);
        printf("inj_%s_silent=%lu\n", sname[s], (unsigned long)c->silent);
        printf("inj_%s_gap_pending=%lu\n", sname[s], (unsigned long)c->gap_pending);
    }
    if (p.open) {
        /* Frames still held back by a delay are sent, so the receiver sees them all. */
        (void)flush_due(&p, UINT64_MAX);
        ms_hal_errors he;
        if (ms_hal_can_get_errors(&p.hal, &he) == MS_HAL_OK) {
            printf("plant_hal_rx_frames=%lu\n", (unsigned long)he.rx_frames);
            printf("plant_hal_tx_frames=%lu\n", (unsigned long)he.tx_frames);
            printf("plant_hal_rx_overflow=%lu\n", (unsigned long)he.rx_overflow);
            printf("plant_hal_tx_retries=%lu\n", (unsigned long)he.tx_retries);
            printf("plant_hal_error_frames=%lu\n", (unsigned long)he.error_frames);
        }
        ms_linux_can_close(&p.can);
    }
    return rc;
}
