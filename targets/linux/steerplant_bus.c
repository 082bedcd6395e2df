/* steerplant_bus.c - the plant's steering provider (steerplant.h): the demand
 * and speed frames with the fault plan, the wheel commands back (lockstep,
 * realtime), or the in-process core through the bus encoding (local). */
#include <errno.h>
#include <stdio.h>
#include <string.h>

#include "ms_e2e.h"
#include "ms_proto.h"
#include "ms_rng.h"
#include "steerplant.h"

uint64_t mono_us(void)
{
    uint64_t t = 0;
    (void)ms_linux_clock_now(NULL, &t);
    return t;
}

/* Sleep on the bus HAL's clock (only with a bus open: realtime pacing, send retries). */
static void sleep_until_us(const plant *p, uint64_t t_us)
{
    /* A signal ends the HAL's sleep early: sleep again until the time has come. */
    while (mono_us() < t_us)
        if (ms_hal_sleep_until_us(&p->hal, t_us) != MS_HAL_OK) break;
}

/* SplitMix64 (sim/ms_rng.h): a fixed, documented generator, so a seed gives the
 * same faults anywhere. */
static double rng_uniform(plant *p)
{
    return (double)(ms_splitmix64(&p->rng) >> 11) * (1.0 / 9007199254740992.0);
}

int plant_open_can(plant *p, const char *ifname)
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
        if (st == MS_HAL_EBUSY) sleep_until_us(p, mono_us() + 200u);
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

int plant_flush_due(plant *p, uint64_t now_rel_us)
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
int plant_provider(void *ctx, const ms_steer_input *in, uint32_t now_us, ms_steer_output *out)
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
        sleep_until_us(p, p->t0_us + now_us);
        if (p->flt.delay_ms > 0 && t_s >= p->flt.delay_at_s)
            due = now_us + (uint64_t)(p->flt.delay_ms * 1000.0);
        if (plant_flush_due(p, now_us) != 0) return p->err_rc = 4;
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
            (void)ms_hal_can_wait(&p->hal, deadline, &readable);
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

