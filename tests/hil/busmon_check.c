/* busmon_check.c - see busmon_check.h. */
#include "busmon_check.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "ms_e2e.h"
#include "ms_proto.h"

#define Q29 536870912.0
#define Q16 65536.0
/* One LSB of the wheel angle on the bus (2^-22 rad) in Q29 units: the
 * quantisation a receiver may see beyond the core's exact slew step. */
#define WHEEL_LSB_Q29 128.0

void busmon_init(busmon *m, const ms_steer_cfg *cfg, uint32_t step_us)
{
    memset(m, 0, sizeof *m);
    m->cfg = *cfg;
    m->step_us = step_us;
}

static void violation(busmon *m, const char *what)
{
    if (m->first_violation[0] == '\0')
        snprintf(m->first_violation, sizeof m->first_violation, "%s", what);
}

static bool crc_ok(ms_msg_index idx, const ms_can_frame *f)
{
    const ms_msg_def *d = &ms_proto_msgs[idx];
    if (d->data_id == 0 || f->len < 2) return true;
    return ms_e2e_crc(d->data_id, f->data, f->len) == f->data[0];
}

static void wheel_frame(busmon *m, ms_msg_index idx, const ms_can_frame *f)
{
    uint8_t axle = 0;
    ms_msg_wheel w;
    char why[256];
    m->st.wheel++;
    if (!crc_ok(idx, f)) {
        m->st.wheel_bad_crc++;
        violation(m, "wheel frame with a wrong CRC");
    }
    if (ms_proto_decode_wheel(f, &axle, &w) != MS_PROTO_OK) {
        m->st.wheel_bad_decode++;
        violation(m, "wheel frame that does not decode");
        return;
    }
    if (axle >= m->cfg.n_axles) {
        m->st.wheel_bad_axle++;
        violation(m, "wheel frame for an axle the configuration does not have");
        return;
    }
    uint8_t ctr = ms_e2e_counter_of(f->data);
    if (m->seen[axle] && ctr != (uint8_t)((m->last_counter[axle] + 1u) % MS_E2E_COUNTER_MOD))
        m->st.wheel_bad_counter++;
    m->last_counter[axle] = ctr;
    for (unsigned s = 0; s < MS_WHEELS_PER_AXLE; s++) {
        const ms_wheel_cfg *wc = &m->cfg.axle[axle].wheel[s];
        double a = w.angle_rad[s] / Q29;
        double lim = wc->mech_limit_rad / Q29;
        double r = fabs(a) / lim;
        if (r > m->st.max_limit_ratio) m->st.max_limit_ratio = r;
        if (fabs(a) > lim + WHEEL_LSB_Q29 / Q29) {
            m->st.limit_violations++;
            snprintf(why, sizeof why, "axle %u wheel %u: %.7f rad beyond its limit %.7f rad",
                     axle + 1u, s, a, lim);
            violation(m, why);
        }
        double prev = m->seen[axle] ? m->last_angle[axle][s] / Q29 : 0.0;
        double step = (wc->slew_limit_radps / Q16) * (m->step_us / 1e6);
        double d = fabs(a - prev);
        if (step > 0 && d / step > m->st.max_slew_ratio) m->st.max_slew_ratio = d / step;
        if (d > step + WHEEL_LSB_Q29 / Q29) {
            m->st.slew_violations++;
            snprintf(why, sizeof why, "axle %u wheel %u: step %.7f rad beyond the slew limit %.7f rad/step",
                     axle + 1u, s, d, step);
            violation(m, why);
        }
        m->last_angle[axle][s] = w.angle_rad[s];
    }
    m->seen[axle] = true;
}

static void status_frame(busmon *m, const ms_can_frame *f)
{
    ms_msg_status s;
    m->st.status++;
    if (!crc_ok(MS_MSG_STATUS, f)) {
        m->st.status_bad_crc++;
        violation(m, "status frame with a wrong CRC");
    }
    if (ms_proto_decode_status(f, &s) != MS_PROTO_OK) {
        m->st.status_bad_decode++;
        violation(m, "status frame that does not decode");
        return;
    }
    m->st.fault_bits_seen |= s.faults;
    m->status_since_demand++;
    bool safe = s.state == MS_NODE_SAFE;
    bool was_safe = m->status_seen && m->last_state == MS_NODE_SAFE;
    if (safe && !was_safe) {
        m->st.safe_entries++;
        /* Only an entry after some valid demand measures a reaction to silence. */
        if (m->demand_seen) {
            m->st.cycles_to_safe_last = m->status_since_demand;
            if (m->status_since_demand > m->st.cycles_to_safe_max)
                m->st.cycles_to_safe_max = m->status_since_demand;
        }
    }
    if (!safe && was_safe) m->st.safe_exits++;
    m->last_state = s.state;
    m->status_seen = true;
}

void busmon_frame(busmon *m, const ms_can_frame *f)
{
    ms_msg_index idx;
    m->st.frames++;
    if (!ms_proto_find(f->id, &idx) || (f->flags & (MS_CAN_FLAG_EXTENDED | MS_CAN_FLAG_RTR | MS_CAN_FLAG_ERROR))) {
        m->st.unknown_id++;
        return;
    }
    if (idx == MS_MSG_DEMAND) {
        ms_msg_demand d;
        m->st.demand++;
        if (!crc_ok(idx, f)) m->st.demand_bad_crc++;
        else { m->status_since_demand = 0; m->demand_seen = true; }
        if (ms_proto_decode_demand(f, &d) != MS_PROTO_OK) m->st.demand_bad_decode++;
    } else if (idx == MS_MSG_SPEED) {
        ms_msg_speed sp;
        m->st.speed++;
        if (!crc_ok(idx, f)) m->st.speed_bad_crc++;
        if (ms_proto_decode_speed(f, &sp) != MS_PROTO_OK) m->st.speed_bad_decode++;
    } else if (idx >= MS_MSG_WHEEL_1 && idx < MS_MSG_WHEEL_1 + MS_MAX_AXLES) {
        wheel_frame(m, idx, f);
    } else if (idx == MS_MSG_STATUS) {
        status_frame(m, f);
    } else if (idx == MS_MSG_HEARTBEAT) {
        ms_msg_heartbeat h;
        m->st.heartbeat++;
        if (ms_proto_decode_heartbeat(f, &h) != MS_PROTO_OK) m->st.heartbeat_bad_decode++;
    } else {
        m->st.unknown_id++;
    }
}

void busmon_print(const busmon *m)
{
    const busmon_stats *s = &m->st;
#define P(k) printf("busmon_" #k "=%lu\n", (unsigned long)s->k)
    P(frames); P(unknown_id);
    P(demand); P(demand_bad_crc); P(demand_bad_decode);
    P(speed); P(speed_bad_crc); P(speed_bad_decode);
    P(wheel); P(wheel_bad_decode); P(wheel_bad_crc); P(wheel_bad_counter); P(wheel_bad_axle);
    P(limit_violations); P(slew_violations);
    P(status); P(status_bad_decode); P(status_bad_crc);
    P(heartbeat); P(heartbeat_bad_decode);
    P(safe_entries); P(safe_exits); P(cycles_to_safe_max); P(cycles_to_safe_last);
#undef P
    printf("busmon_fault_bits_seen=0x%03lx\n", (unsigned long)s->fault_bits_seen);
    printf("busmon_max_limit_ratio=%.6f\n", s->max_limit_ratio);
    printf("busmon_max_slew_ratio=%.6f\n", s->max_slew_ratio);
    printf("busmon_first_violation=%s\n", m->first_violation[0] ? m->first_violation : "none");
}
