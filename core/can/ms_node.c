/* ms_node.c - receive/check/step/transmit logic of the steering node. */
#include "ms_node.h"

const ms_node_cfg ms_node_cfg_default = { .max_delta = 2u, .heartbeat_period_us = 100000u };

ms_node_init_result ms_node_init(ms_node *n, const ms_steer_cfg *cfg, const ms_steer_params *par,
                                 const ms_node_cfg *ncfg)
{
    if (!n || !cfg || !par || !ncfg)
        return MS_NODE_E_NODE_CFG;
    if (ncfg->max_delta < 1u || ncfg->max_delta >= MS_E2E_COUNTER_MOD || ncfg->heartbeat_period_us == 0u)
        return MS_NODE_E_NODE_CFG;
    *n = (ms_node){0};
    ms_steer_init_result r = ms_steer_init(&n->core_, cfg, par);
    if (r == MS_STEER_E_CONFIG)
        return MS_NODE_E_CONFIG;
    if (r != MS_STEER_OK)
        return MS_NODE_E_PARAMS;
    n->cfg_ = *ncfg;
    ms_e2e_rx_cfg dc = { .data_id = ms_proto_msgs[MS_MSG_DEMAND].data_id, .len = ms_proto_msgs[MS_MSG_DEMAND].dlc,
                         .max_delta = ncfg->max_delta, .timeout_us = par->demand_timeout_us };
    ms_e2e_rx_cfg sc = { .data_id = ms_proto_msgs[MS_MSG_SPEED].data_id, .len = ms_proto_msgs[MS_MSG_SPEED].dlc,
                         .max_delta = ncfg->max_delta, .timeout_us = par->speed_timeout_us };
    if (!ms_e2e_rx_init(&n->demand_rx_, &dc) || !ms_e2e_rx_init(&n->speed_rx_, &sc))
        return MS_NODE_E_PARAMS;  /* a zero timeout */
    n->demand_.kind = MS_DEMAND_FRACTION;
    n->demand_.mapping = MS_MAP_LINEAR;
    n->demand_stale_ = n->speed_stale_ = true;
    n->state_ = MS_NODE_INIT;
    return MS_NODE_OK;
}

static uint16_t seq_fault_bits(ms_e2e_result e, uint16_t crc_bit, uint16_t seq_bit, uint16_t inv_bit)
{
    switch (e) {
    case MS_E2E_WRONG_CRC: return crc_bit;
    case MS_E2E_REPEATED:
    case MS_E2E_WRONG_SEQUENCE:
    case MS_E2E_OK_SOME_LOST: return seq_bit;
    case MS_E2E_WRONG_LENGTH: return inv_bit;
    case MS_E2E_OK:
    case MS_E2E_INITIAL: return 0u;
    }
    return 0u;
}

/* The E2E check of a demand or speed frame: its class into res->e2e, its
 * fault bits latched for the next status frame; true when the payload may be used. */
static bool e2e_accept(ms_node *n, ms_e2e_rx *rx, const ms_can_frame *f, uint32_t now_us, uint16_t crc_bit,
                       uint16_t seq_bit, uint16_t inv_bit, ms_node_rx_result *res)
{
    res->e2e = ms_e2e_rx_check(rx, f->data, f->len, now_us);
    n->faults_latched_ |= seq_fault_bits(res->e2e, crc_bit, seq_bit, inv_bit);
    return ms_e2e_accepted(res->e2e);
}

ms_node_rx_result ms_node_rx(ms_node *n, const ms_can_frame *f, uint32_t now_us)
{
    ms_node_rx_result res = { MS_NODE_RX_IGNORED, MS_E2E_OK, MS_PROTO_OK, false };
    n->cnt_.rx_frames++;
    if (f->flags & (MS_CAN_FLAG_EXTENDED | MS_CAN_FLAG_RTR | MS_CAN_FLAG_ERROR) ||
        (f->id != MS_ID_DEMAND && f->id != MS_ID_SPEED) || f->len > MS_CAN_MAX_DLC) {
        n->cnt_.rx_ignored++;
        return res;
    }
    if (f->id == MS_ID_DEMAND) {
        res.kind = MS_NODE_RX_DEMAND;
        if (!e2e_accept(n, &n->demand_rx_, f, now_us, MS_FLT_DEMAND_CRC, MS_FLT_DEMAND_SEQ, MS_FLT_DEMAND_INVALID,
                        &res))
            return res;
        ms_msg_demand d;
        res.proto = ms_proto_decode_demand(f, &d);
        /* Beyond what this vehicle's core accepts (an angle past axle 1's
         * maximum, inside the bus's +-pi/2): discarded like a value beyond the
         * bus range, so the last good demand stays in use and steering goes on,
         * instead of one safe-state step per such frame. */
        if (res.proto == MS_PROTO_OK && !ms_steer_demand_in_range(&n->core_, d.kind, d.demand))
            res.proto = MS_PROTO_E_RANGE;
        if (res.proto != MS_PROTO_OK) {
            n->cnt_.demand_invalid++;
            n->faults_latched_ |= MS_FLT_DEMAND_INVALID;
            return res;
        }
        n->demand_ = d;
        n->have_demand_ = true;
        n->demand_expired_ = false;
        n->demand_time_us_ = now_us;
        n->demand_counter_ = ms_e2e_counter_of(f->data);
        n->cnt_.demand_used++;
        res.used = true;
    } else {
        res.kind = MS_NODE_RX_SPEED;
        if (!e2e_accept(n, &n->speed_rx_, f, now_us, MS_FLT_SPEED_CRC, MS_FLT_SPEED_SEQ, MS_FLT_SPEED_INVALID, &res))
            return res;
        ms_msg_speed s;
        res.proto = ms_proto_decode_speed(f, &s);
        /* Out of range, unlike a demand, is not ridden out on the last good
         * value: the speed decides the rear axles' authority, so the core's
         * safe state takes over at once, for as long as the speed stays out of
         * range.  Beyond this vehicle's speed_max the core sees the value
         * (MS_ST_SPEED_RANGE); beyond the bus range (+-100 m/s) there is no
         * value to give, and the speed counts as invalid (MS_ST_SPEED_MISSING). */
        if (res.proto == MS_PROTO_E_RANGE) {
            s = (ms_msg_speed){ false, 0, 0 };
        } else if (res.proto == MS_PROTO_OK && s.valid && !ms_steer_speed_in_range(&n->core_, s.speed_mps)) {
            res.proto = MS_PROTO_E_RANGE;
        } else if (res.proto != MS_PROTO_OK) {
            return res;  /* not reached: E2E has checked the length */
        }
        n->speed_ = s;
        n->have_speed_ = true;
        n->speed_expired_ = false;
        n->speed_time_us_ = now_us;
        if (res.proto != MS_PROTO_OK) {
            n->cnt_.speed_invalid++;
            n->faults_latched_ |= MS_FLT_SPEED_INVALID;
            return res;
        }
        n->cnt_.speed_used++;
        res.used = true;
    }
    return res;
}

/* The one freshness decision of a stream per step (the rule of
 * ms_steer_fresh on the time of the last used frame), handed to the core, to
 * the status frame and to the counters.  Once stale, a stream stays stale
 * until its next frame that passes E2E and decoding: a 32-bit age that wraps after 71 minutes of
 * silence never makes an old value fresh again.  Counts fresh -> stale
 * transitions; returns true when fresh. */
static bool decide_fresh(bool have, bool *expired, uint32_t t_us, uint32_t now_us, uint32_t timeout_us,
                         bool *stale, uint32_t *events)
{
    if (have && !*expired && !ms_steer_fresh(now_us, t_us, timeout_us))
        *expired = true;
    const bool s = !have || *expired;
    if (s && !*stale)
        (*events)++;
    *stale = s;
    return !s;
}

/* The heartbeat keeps to its own grid (first send + k * period), not to the
 * time of the last send: steps arrive with wake-up jitter, and timing from the
 * actual send would add up to one node period of delay to every heartbeat
 * (100 ms becoming 100-110 ms).  It goes out with the step nearest to its due
 * time, i.e. at most half a node step early. */
static bool heartbeat_due(const ms_node *n, uint32_t now_us)
{
    if (!n->hb_sent_)
        return true;
    uint32_t early = ms_steer_params_of(&n->core_)->step_us / 2u;
    return (int32_t)(now_us + early - n->next_hb_us_) >= 0;
}

static void heartbeat_sent(ms_node *n, uint32_t now_us)
{
    n->next_hb_us_ = n->hb_sent_ ? n->next_hb_us_ + n->cfg_.heartbeat_period_us : now_us + n->cfg_.heartbeat_period_us;
    n->hb_sent_ = true;
    /* A whole period late (the caller paused): back on a grid from now, no burst. */
    if ((int32_t)(now_us - n->next_hb_us_) >= 0)
        n->next_hb_us_ = now_us + n->cfg_.heartbeat_period_us;
}

size_t ms_node_step(ms_node *n, uint32_t now_us, ms_can_frame out[MS_NODE_MAX_TX])
{
    const ms_steer_params *par = ms_steer_params_of(&n->core_);
    const bool dfresh = decide_fresh(n->have_demand_, &n->demand_expired_, n->demand_time_us_, now_us,
                                     par->demand_timeout_us, &n->demand_stale_, &n->cnt_.demand_stale_events);
    const bool sfresh = decide_fresh(n->have_speed_, &n->speed_expired_, n->speed_time_us_, now_us,
                                     par->speed_timeout_us, &n->speed_stale_, &n->cnt_.speed_stale_events);
    const bool dstale = !dfresh, sstale = !sfresh;

    ms_steer_input in;
    in.demand_kind = n->demand_.kind;
    in.mapping = n->demand_.mapping;
    in.demand = n->have_demand_ ? n->demand_.demand : 0;
    in.demand_time_us = n->demand_time_us_;   /* not read: freshness is decided above */
    in.speed_valid = n->have_speed_ && n->speed_.valid;
    in.speed_mps = n->have_speed_ ? n->speed_.speed_mps : 0;
    in.speed_time_us = n->speed_time_us_;

    uint32_t st = ms_steer_step_fresh(&n->core_, &in, dfresh, sfresh, &n->out_);
    n->cnt_.steps++;
    if (st & MS_ST_SAFE) {
        n->cnt_.safe_steps++;
        /* Init until the first step with valid inputs: "never commanded" and
         * "lost its inputs" are different answers for an integrator. */
        if (n->state_ != MS_NODE_INIT)
            n->state_ = MS_NODE_SAFE;
    } else {
        n->state_ = MS_NODE_ACTIVE;
    }

    size_t k = 0;
    uint8_t n_axles = ms_steer_config(&n->core_)->n_axles;
    for (uint8_t a = 0; a < n_axles && a < MS_MAX_AXLES; a++) {
        ms_msg_wheel w;
        w.demand_counter = n->demand_counter_;
        w.angle_rad[MS_LEFT] = n->out_.angle_rad[a][MS_LEFT];
        w.angle_rad[MS_RIGHT] = n->out_.angle_rad[a][MS_RIGHT];
        ms_msg_index mi = (ms_msg_index)(MS_MSG_WHEEL_1 + a);
        if (ms_proto_encode_wheel(a, &w, n->tx_counter_[mi], &out[k]) == MS_PROTO_OK) {
            n->tx_counter_[mi] = (uint8_t)((n->tx_counter_[mi] + 1u) & 0x0Fu);
            k++;
        } else {
            n->cnt_.encode_errors++;
        }
    }

    ms_msg_status s;
    s.state = (uint8_t)n->state_;
    s.core_status = (uint16_t)(st & 0x0FFFu);
    s.faults = (uint16_t)((n->faults_latched_ | (dstale ? MS_FLT_DEMAND_STALE : 0u) |
                           (sstale ? MS_FLT_SPEED_STALE : 0u)) & 0x0FFFu);
    s.overruns = (uint8_t)(n->cnt_.overruns > 255u ? 255u : n->cnt_.overruns);
    s.demand_seq = n->demand_.seq;
    if (ms_proto_encode_status(&s, n->tx_counter_[MS_MSG_STATUS], &out[k]) == MS_PROTO_OK) {
        n->tx_counter_[MS_MSG_STATUS] = (uint8_t)((n->tx_counter_[MS_MSG_STATUS] + 1u) & 0x0Fu);
        k++;
        n->faults_latched_ = 0;
    } else {
        n->cnt_.encode_errors++;
    }

    if (heartbeat_due(n, now_us)) {
        ms_msg_heartbeat hb = { (uint8_t)n->state_, n->hb_counter_ };
        if (ms_proto_encode_heartbeat(&hb, &out[k]) == MS_PROTO_OK) {
            k++;
            n->hb_counter_++;
            heartbeat_sent(n, now_us);
        } else {
            n->cnt_.encode_errors++;
        }
    }
    n->cnt_.tx_frames += (uint32_t)k;
    return k;
}

void ms_node_note_overrun(ms_node *n)
{
    n->cnt_.overruns++;
    n->faults_latched_ |= MS_FLT_OVERRUN;
}

void ms_node_note_tx_failure(ms_node *n)
{
    n->cnt_.tx_failures++;
    n->faults_latched_ |= MS_FLT_TX;
}

void ms_node_note_bus_error(ms_node *n)
{
    n->cnt_.bus_errors++;
    n->faults_latched_ |= MS_FLT_BUS;
}

void ms_node_signal_counters(const ms_node *n, bool speed, ms_node_counter out[MS_NODE_N_SIGNAL_COUNTERS])
{
    const ms_e2e_counters *e = speed ? &n->speed_rx_.cnt : &n->demand_rx_.cnt;
    /* "ok" is what the node used, not the E2E class: a frame that passes E2E
     * and then fails the range check is out_of_range only. */
    out[0] = (ms_node_counter){ "ok", speed ? n->cnt_.speed_used : n->cnt_.demand_used };
    out[1] = (ms_node_counter){ "initial", e->initial };
    out[2] = (ms_node_counter){ "wrong_crc", e->wrong_crc };
    out[3] = (ms_node_counter){ "repeated", e->repeated };
    out[4] = (ms_node_counter){ "lost_events", e->lost_events };
    out[5] = (ms_node_counter){ "lost_frames", e->lost_frames };
    out[6] = (ms_node_counter){ "wrong_sequence", e->wrong_sequence };
    out[7] = (ms_node_counter){ "wrong_length", e->wrong_length };
    out[8] = (ms_node_counter){ "out_of_range", speed ? n->cnt_.speed_invalid : n->cnt_.demand_invalid };
    out[9] = (ms_node_counter){ "stale_events", speed ? n->cnt_.speed_stale_events : n->cnt_.demand_stale_events };
}

void ms_node_note_ecu_fault(ms_node *n)
{
    n->cnt_.ecu_faults++;
    n->faults_latched_ |= MS_FLT_ECU;
}
