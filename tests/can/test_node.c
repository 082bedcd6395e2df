/* test_node.c - the node logic against a test plant over the in-memory bus,
 * compared with the steering core called directly. */
#include "mem/ms_hal_mem.h"
#include "ms_node.h"
#include "ms_test.h"

#include <string.h>

#define PERIOD 10000u

typedef struct {
    ms_mem_bus bus;
    ms_hal plant, ecu;
    ms_node node;
    uint8_t dctr, sctr;
    uint16_t seq;
    ms_e2e_rx wheel_rx[MS_MAX_AXLES], status_rx;
    ms_msg_wheel wheel[MS_MAX_AXLES];
    unsigned n_wheel;
    ms_msg_status status;
    bool got_status;
    unsigned heartbeats;
    ms_msg_heartbeat hb;
    unsigned e2e_bad;    /* frames failing the plant's own E2E check */
} rig;

static rig R;  /* large (queues): static, not on the stack */

static void rig_init(void)
{
    ms_mem_bus_init(&R.bus);
    ms_mem_bus_add_node(&R.bus, &R.plant, NULL);
    ms_mem_bus_add_node(&R.bus, &R.ecu, NULL);
    R.dctr = R.sctr = 0;
    R.seq = 0;
    R.heartbeats = 0;
    R.e2e_bad = 0;
    MS_CHECK_EQ_INT(ms_node_init(&R.node, &ms_cfg_original, &ms_steer_params_default, &ms_node_cfg_default), MS_NODE_OK);
    for (unsigned a = 0; a < MS_MAX_AXLES; a++) {
        const ms_msg_def *m = &ms_proto_msgs[MS_MSG_WHEEL_1 + a];
        ms_e2e_rx_cfg c = { m->data_id, m->dlc, 1, 50000 };
        ms_e2e_rx_init(&R.wheel_rx[a], &c);
    }
    ms_e2e_rx_cfg c = { ms_proto_msgs[MS_MSG_STATUS].data_id, 8, 1, 50000 };
    ms_e2e_rx_init(&R.status_rx, &c);
}

static uint32_t now32(void)
{
    uint64_t t;
    ms_hal_now_us(&R.ecu, &t);
    return (uint32_t)t;
}

/* The node side of one cycle, as steerd does it: drain, step, send. */
static size_t node_cycle(void)
{
    ms_can_frame f, out[MS_NODE_MAX_TX];
    while (ms_hal_can_recv(&R.ecu, &f) == MS_HAL_OK)
        ms_node_rx(&R.node, &f, (uint32_t)f.timestamp_us);
    size_t k = ms_node_step(&R.node, now32(), out);
    for (size_t i = 0; i < k; i++)
        MS_CHECK_EQ_INT(ms_hal_can_send(&R.ecu, &out[i]), MS_HAL_OK);
    return k;
}

static void plant_send(ms_demand_kind kind, ms_mapping map, ms_q29_t demand, bool valid, ms_q16_t v)
{
    ms_can_frame f;
    ms_msg_speed s = { valid, v, R.seq };
    MS_CHECK_EQ_INT(ms_proto_encode_speed(&s, R.sctr++, &f), MS_PROTO_OK);
    ms_hal_can_send(&R.plant, &f);
    ms_msg_demand d = { kind, map, demand, R.seq++ };
    MS_CHECK_EQ_INT(ms_proto_encode_demand(&d, R.dctr++, &f), MS_PROTO_OK);
    ms_hal_can_send(&R.plant, &f);
}

static void plant_collect(void)
{
    ms_can_frame f;
    R.n_wheel = 0;
    R.got_status = false;
    uint32_t t = now32();
    while (ms_hal_can_recv(&R.plant, &f) == MS_HAL_OK) {
        uint8_t axle;
        ms_msg_wheel w;
        if (ms_proto_decode_wheel(&f, &axle, &w) == MS_PROTO_OK) {
            if (!ms_e2e_accepted(ms_e2e_rx_check(&R.wheel_rx[axle], f.data, f.len, t)))
                R.e2e_bad++;
            R.wheel[axle] = w;
            R.n_wheel++;
        } else if (ms_proto_decode_status(&f, &R.status) == MS_PROTO_OK) {
            if (!ms_e2e_accepted(ms_e2e_rx_check(&R.status_rx, f.data, f.len, t)))
                R.e2e_bad++;
            R.got_status = true;
        } else if (ms_proto_decode_heartbeat(&f, &R.hb) == MS_PROTO_OK) {
            R.heartbeats++;
        } else {
            R.e2e_bad++;
        }
    }
}

static void run_normal(unsigned n, unsigned *k);

/* Before any valid input the node says Init (not Safe) on the bus: the core
 * is in its safe state with both stale bits, every wheel at 0.  Init ends with
 * the first step that has valid inputs and never comes back: a later loss of
 * the inputs is Safe. */
static void test_startup_is_init(void)
{
    rig_init();
    MS_CHECK_EQ_INT(node_cycle(), 4 + 1 + 1);  /* 4 axles, status, first heartbeat */
    plant_collect();
    MS_CHECK_EQ_INT(R.n_wheel, 4);
    MS_CHECK(R.got_status);
    MS_CHECK_EQ_INT(R.status.state, MS_NODE_INIT);
    MS_CHECK(R.status.core_status & MS_ST_SAFE);
    MS_CHECK_EQ_INT(R.status.faults, MS_FLT_DEMAND_STALE | MS_FLT_SPEED_STALE);
    MS_CHECK_EQ_INT(R.heartbeats, 1);
    MS_CHECK_EQ_INT(R.hb.state, MS_NODE_INIT);
    for (unsigned a = 0; a < 4; a++)
        MS_CHECK(R.wheel[a].angle_rad[0] == 0 && R.wheel[a].angle_rad[1] == 0);
    MS_CHECK_EQ_INT(R.e2e_bad, 0);
    /* Only a demand, no speed: still Init. */
    unsigned k = 1;
    ms_can_frame f;
    ms_msg_demand d = { MS_DEMAND_FRACTION, MS_MAP_LINEAR, 0, 0 };
    ms_mem_bus_set_time(&R.bus, (uint64_t)k++ * PERIOD);
    MS_CHECK_EQ_INT(ms_proto_encode_demand(&d, R.dctr++, &f), MS_PROTO_OK);
    ms_hal_can_send(&R.plant, &f);
    node_cycle();
    plant_collect();
    MS_CHECK_EQ_INT(R.status.state, MS_NODE_INIT);
    run_normal(1, &k);
    MS_CHECK_EQ_INT(R.status.state, MS_NODE_ACTIVE);
    for (unsigned i = 0; i < 8; i++, k++) {  /* silence: Safe, not Init again */
        ms_mem_bus_set_time(&R.bus, (uint64_t)k * PERIOD);
        node_cycle();
        plant_collect();
    }
    MS_CHECK_EQ_INT(R.status.state, MS_NODE_SAFE);
}

/* The lockstep property the HIL closed loop relies on: over the bus, the node
 * commands exactly what the core computes in process from the same inputs,
 * up to the documented 2^-22 rad quantisation of the wheel frames. */
static void test_lockstep_matches_direct_core(void)
{
    rig_init();
    ms_steer ref;
    MS_CHECK_EQ_INT(ms_steer_init(&ref, &ms_cfg_original, &ms_steer_params_default), MS_STEER_OK);
    unsigned mismatches = 0, active = 0, ref_active = 0, discarded = 0;
    /* The node discards a demand beyond the vehicle's range (an angle past
     * axle 1's maximum inner angle) and keeps the last good one: so does the
     * reference, with a limit taken from the configuration, not the node. */
    const ms_q29_t ang_lim = ms_cfg_original.axle[0].max_inner_rad < 0 ? -ms_cfg_original.axle[0].max_inner_rad
                                                                      : ms_cfg_original.axle[0].max_inner_rad;
    ms_steer_input last = { MS_DEMAND_FRACTION, 0, 0, true, 0, 0, MS_MAP_LINEAR };
    unsigned last_k = 0;
    for (unsigned k = 0; k < 400; k++) {
        ms_mem_bus_set_time(&R.bus, (uint64_t)k * PERIOD);
        ms_mapping map = k < 200 ? MS_MAP_ACKERMANN : MS_MAP_LINEAR;
        ms_demand_kind kind = (k / 100) % 2 ? MS_DEMAND_ANGLE : MS_DEMAND_FRACTION;
        int32_t tri = (int32_t)(k % 100) - 50;                  /* -50..49 */
        ms_q29_t demand = (ms_q29_t)(tri * (MS_Q29_ONE / 60));   /* within [-1, 1] and < 0.84 rad */
        ms_q16_t v = (ms_q16_t)(65536 * 3 + (int32_t)k * 2000);  /* 3 m/s rising through the AWS fade */
        plant_send(kind, map, demand, true, v);
        node_cycle();
        plant_collect();
        uint32_t t = (uint32_t)(k * PERIOD);
        ms_q29_t lim = kind == MS_DEMAND_FRACTION ? MS_Q29_ONE : ang_lim;
        if (demand >= -lim && demand <= lim) {
            last = (ms_steer_input){ kind, demand, t, true, v, t, map };
            last_k = k;
        } else {
            last.speed_mps = v;  /* the speed frame is still used */
            last.speed_time_us = t;
            discarded++;
        }
        ms_steer_output out;
        ms_steer_step(&ref, &last, t, &out);
        MS_CHECK_EQ_INT(R.n_wheel, 4);
        for (unsigned a = 0; a < 4; a++)
            for (unsigned s = 0; s < 2; s++)
                if (R.wheel[a].angle_rad[s] != ms_proto_wheel_angle_on_bus(out.angle_rad[a][s]))
                    mismatches++;
        MS_CHECK_EQ_INT(R.status.core_status, out.status & 0xFFFu);
        MS_CHECK_EQ_INT(R.status.demand_seq, last_k);
        MS_CHECK_EQ_INT(R.wheel[0].demand_counter, last_k % 16);
        MS_CHECK_EQ_INT(R.status.faults & MS_FLT_DEMAND_INVALID, last_k == k ? 0u : MS_FLT_DEMAND_INVALID);
        if (R.status.state == MS_NODE_ACTIVE)
            active++;
        if (!(out.status & MS_ST_SAFE))
            ref_active++;
    }
    MS_CHECK_EQ_INT(mismatches, 0);
    MS_CHECK_EQ_INT(active, ref_active);
    /* Discarded demands keep the last good one until it is older than the
     * timeout (runs of 21-22 discarded frames here: the reference, too, goes
     * stale after 50 ms). */
    MS_CHECK(active >= 200);
    MS_CHECK(discarded >= 50);     /* angle demands of up to 0.82 rad against a 27 deg maximum */
    MS_CHECK_EQ_INT(ms_node_counts(&R.node)->demand_invalid, discarded);
    MS_CHECK_EQ_INT(R.e2e_bad, 0);
    MS_CHECK_EQ_INT(ms_node_demand_e2e(&R.node)->ok, 400);
    MS_CHECK_EQ_INT(R.heartbeats, 40);  /* every 100 ms over 4 s */
}

static void run_normal(unsigned n, unsigned *k)
{
    for (unsigned i = 0; i < n; i++, (*k)++) {
        ms_mem_bus_set_time(&R.bus, (uint64_t)*k * PERIOD);
        plant_send(MS_DEMAND_FRACTION, MS_MAP_ACKERMANN, MS_Q29_ONE / 4, true, 65536 * 3);
        node_cycle();
        plant_collect();
    }
}

static void test_corrupted_demand_is_not_used(void)
{
    rig_init();
    unsigned k = 0;
    run_normal(10, &k);
    MS_CHECK_EQ_INT(R.status.faults, 0);
    ms_mem_simple_faults plan = { MS_ID_DEMAND, 0, 0, 1, 4, 0x01, 0, 0, 0, 0, 0, 0 };
    ms_mem_bus_set_fault_hook(&R.bus, ms_mem_simple_fault_hook, &plan);
    run_normal(1, &k);
    MS_CHECK_EQ_INT(plan.corrupted, 1);
    MS_CHECK(R.status.faults & MS_FLT_DEMAND_CRC);
    MS_CHECK_EQ_INT(R.status.demand_seq, 9);   /* still the last good demand */
    MS_CHECK_EQ_INT(ms_node_demand_e2e(&R.node)->wrong_crc, 1);
    MS_CHECK_EQ_INT(ms_node_counts(&R.node)->demand_used, 10);
    run_normal(1, &k);                         /* counter jumped by 2: accepted, one lost */
    MS_CHECK_EQ_INT(R.status.faults, MS_FLT_DEMAND_SEQ);
    MS_CHECK_EQ_INT(R.status.demand_seq, 11);
    run_normal(1, &k);
    MS_CHECK_EQ_INT(R.status.faults, 0);       /* event bits clear after one status frame */
    MS_CHECK_EQ_INT(R.status.state, MS_NODE_ACTIVE);
}

static void test_repeated_demand_rejected(void)
{
    rig_init();
    unsigned k = 0;
    run_normal(5, &k);
    R.dctr--;  /* resend with the previous counter */
    ms_mem_bus_set_time(&R.bus, (uint64_t)k * PERIOD);
    ms_can_frame f;
    ms_msg_demand d = { MS_DEMAND_FRACTION, MS_MAP_ACKERMANN, MS_Q29_ONE / 2, 999 };
    ms_proto_encode_demand(&d, R.dctr++, &f);
    ms_hal_can_send(&R.plant, &f);
    node_cycle();
    plant_collect();
    MS_CHECK(R.status.faults & MS_FLT_DEMAND_SEQ);
    MS_CHECK_EQ_INT(ms_node_demand_e2e(&R.node)->repeated, 1);
    MS_CHECK(R.status.demand_seq != 999);
}

static void test_out_of_range_demand_rejected(void)
{
    rig_init();
    unsigned k = 0;
    run_normal(5, &k);
    /* A correctly protected frame whose fraction is 1.5: build it as an angle,
     * flip DemandKind to fraction and protect it again. */
    ms_can_frame f;
    ms_msg_demand d = { MS_DEMAND_ANGLE, MS_MAP_LINEAR, MS_Q29_ONE + MS_Q29_ONE / 2, 777 };
    MS_CHECK_EQ_INT(ms_proto_encode_demand(&d, R.dctr++, &f), MS_PROTO_OK);
    f.data[1] = (uint8_t)(f.data[1] & ~0x10u);
    ms_e2e_protect(ms_proto_msgs[MS_MSG_DEMAND].data_id, f.data, 8, ms_e2e_counter_of(f.data));
    ms_mem_bus_set_time(&R.bus, (uint64_t)k * PERIOD);
    ms_hal_can_send(&R.plant, &f);
    node_cycle();
    plant_collect();
    MS_CHECK_EQ_INT(R.status.faults, MS_FLT_DEMAND_INVALID);
    MS_CHECK_EQ_INT(ms_node_counts(&R.node)->demand_invalid, 1);
    MS_CHECK(R.status.demand_seq != 777);
    /* The reported counters (steerd's demand_ok, demand_out_of_range, ...):
     * "ok" is what was used, not every frame that passed E2E. */
    ms_node_counter c[MS_NODE_N_SIGNAL_COUNTERS];
    ms_node_signal_counters(&R.node, false, c);
    MS_CHECK(!strcmp(c[0].name, "ok") && c[0].value == 5);
    MS_CHECK(!strcmp(c[8].name, "out_of_range") && c[8].value == 1);
    MS_CHECK_EQ_INT(ms_node_demand_e2e(&R.node)->ok, 6);
}

/* An angle demand inside the bus range (+-pi/2) but beyond axle 1's maximum
 * inner angle: discarded and counted like any out-of-range demand; the node
 * stays Active on the last good demand (it used to give one safe-state step). */
static void test_angle_beyond_vehicle_limit_discarded(void)
{
    rig_init();
    unsigned k = 0;
    run_normal(5, &k);
    ms_q29_t mx = ms_cfg_original.axle[0].max_inner_rad;
    ms_q29_t beyond = (mx < 0 ? -mx : mx) + 1;
    ms_can_frame f;
    ms_msg_demand d = { MS_DEMAND_ANGLE, MS_MAP_ACKERMANN, beyond, 555 };
    MS_CHECK_EQ_INT(ms_proto_encode_demand(&d, R.dctr++, &f), MS_PROTO_OK);
    ms_mem_bus_set_time(&R.bus, (uint64_t)k * PERIOD);
    ms_node_rx_result r = ms_node_rx(&R.node, &f, (uint32_t)(k * PERIOD));
    MS_CHECK(r.kind == MS_NODE_RX_DEMAND && ms_e2e_accepted(r.e2e) && r.proto == MS_PROTO_E_RANGE && !r.used);
    node_cycle();
    plant_collect();
    MS_CHECK_EQ_INT(R.status.state, MS_NODE_ACTIVE);
    MS_CHECK_EQ_INT(R.status.core_status & MS_ST_SAFE, 0);
    MS_CHECK_EQ_INT(R.status.faults, MS_FLT_DEMAND_INVALID);
    MS_CHECK_EQ_INT(R.status.demand_seq, 4);
    MS_CHECK_EQ_INT(ms_node_counts(&R.node)->demand_invalid, 1);
    /* Exactly at the limit: used. */
    k++;
    d.demand = beyond - 1;
    d.seq = 556;
    MS_CHECK_EQ_INT(ms_proto_encode_demand(&d, R.dctr++, &f), MS_PROTO_OK);
    ms_mem_bus_set_time(&R.bus, (uint64_t)k * PERIOD);
    MS_CHECK(ms_node_rx(&R.node, &f, (uint32_t)(k * PERIOD)).used);
    node_cycle();
    plant_collect();
    MS_CHECK_EQ_INT(R.status.state, MS_NODE_ACTIVE);
    MS_CHECK_EQ_INT(R.status.demand_seq, 556);
}

static void test_silence_reaches_safe_within_two_periods(void)
{
    rig_init();
    unsigned k = 0;
    run_normal(20, &k);
    uint32_t last_rx = (uint32_t)((k - 1) * PERIOD);
    MS_CHECK_EQ_INT(R.status.state, MS_NODE_ACTIVE);
    uint32_t t_safe = 0;
    for (unsigned i = 0; i < 20 && !t_safe; i++, k++) {
        ms_mem_bus_set_time(&R.bus, (uint64_t)k * PERIOD);
        node_cycle();
        plant_collect();
        uint32_t t = (uint32_t)(k * PERIOD);
        if (R.status.state == MS_NODE_SAFE)
            t_safe = t;
        else
            MS_CHECK_MSG(t - last_rx <= ms_steer_params_default.demand_timeout_us,
                         "still active %u us after the last demand", (unsigned)(t - last_rx));
    }
    MS_CHECK(t_safe != 0);
    MS_CHECK(t_safe - last_rx <= ms_steer_params_default.demand_timeout_us + 2u * PERIOD);
    MS_CHECK(R.status.faults & MS_FLT_DEMAND_STALE);
    MS_CHECK_EQ_INT(ms_node_counts(&R.node)->demand_stale_events, 1);
    /* The sender comes back with any counter: resynchronised and active again. */
    R.dctr = (uint8_t)(R.dctr + 7u);
    run_normal(3, &k);
    MS_CHECK_EQ_INT(R.status.state, MS_NODE_ACTIVE);
    MS_CHECK_EQ_INT(R.status.faults & MS_FLT_DEMAND_STALE, 0);
}

/* Freshness is decided once per step by the node and latched: after the
 * demand went stale, no later step finds it fresh again, not even when the
 * 32-bit microsecond age wraps (2^32 us = 71.6 min of silence) and the old
 * receive time looks recent. */
static void test_stale_survives_clock_wrap(void)
{
    rig_init();
    unsigned k = 0;
    run_normal(5, &k);
    MS_CHECK_EQ_INT(R.status.state, MS_NODE_ACTIVE);
    const uint64_t last_rx = (uint64_t)(k - 1u) * PERIOD;
    ms_mem_bus_set_time(&R.bus, last_rx + 10u * PERIOD);   /* beyond the 50 ms timeout */
    node_cycle();
    plant_collect();
    MS_CHECK_EQ_INT(R.status.state, MS_NODE_SAFE);
    MS_CHECK(R.status.faults & MS_FLT_DEMAND_STALE);
    /* one wrap later the low 32 bits are 20 ms after the last receive time */
    ms_mem_bus_set_time(&R.bus, last_rx + ((uint64_t)1 << 32) + 2u * PERIOD);
    node_cycle();
    plant_collect();
    MS_CHECK_EQ_INT(R.status.state, MS_NODE_SAFE);
    MS_CHECK(R.status.faults & MS_FLT_DEMAND_STALE);
    MS_CHECK(R.status.faults & MS_FLT_SPEED_STALE);
    MS_CHECK_EQ_INT(ms_node_counts(&R.node)->demand_stale_events, 1);
    /* new frames: fresh again */
    k = (unsigned)((last_rx + ((uint64_t)1 << 32)) / PERIOD + 3u);
    run_normal(2, &k);
    MS_CHECK_EQ_INT(R.status.state, MS_NODE_ACTIVE);
}

static void test_speed_invalid_is_safe(void)
{
    rig_init();
    unsigned k = 0;
    run_normal(5, &k);
    ms_mem_bus_set_time(&R.bus, (uint64_t)k * PERIOD);
    plant_send(MS_DEMAND_FRACTION, MS_MAP_LINEAR, 0, false, 0);
    node_cycle();
    plant_collect();
    MS_CHECK(R.status.core_status & MS_ST_SPEED_MISSING);
    MS_CHECK_EQ_INT(R.status.state, MS_NODE_SAFE);
}

/* A speed out of range (beyond speed_max, 120 km/h, inside the bus range; or
 * beyond the bus range of +-100 m/s) puts the node in Safe at once with the
 * "speed invalid" fault bit and the out-of-range count, for as long as it
 * lasts; the next speed in range brings it back. */
static void test_speed_out_of_range_is_safe(void)
{
    const ms_q16_t fast[] = { ms_steer_params_default.speed_max_mps + 1, -(50 * 65536) };
    const uint32_t core_bit[] = { MS_ST_SPEED_RANGE, MS_ST_SPEED_MISSING };
    for (unsigned c = 0; c < 3; c++) {
        rig_init();
        unsigned k = 0;
        run_normal(5, &k);
        ms_mem_bus_set_time(&R.bus, (uint64_t)k++ * PERIOD);
        if (c < 2) {
            plant_send(MS_DEMAND_FRACTION, MS_MAP_LINEAR, 0, true, fast[c]);
        } else {
            /* 150 m/s: a correctly protected frame beyond the bus range,
             * made from a valid one (Speed is bits 16..47). */
            ms_can_frame f;
            ms_msg_speed sp = { true, 0, 0 };
            MS_CHECK_EQ_INT(ms_proto_encode_speed(&sp, R.sctr++, &f), MS_PROTO_OK);
            uint32_t raw = 150u * 65536u;
            for (int i = 0; i < 4; i++)
                f.data[2 + i] = (uint8_t)(raw >> (8 * i));
            ms_e2e_protect(ms_proto_msgs[MS_MSG_SPEED].data_id, f.data, 8, ms_e2e_counter_of(f.data));
            ms_node_rx_result r = ms_node_rx(&R.node, &f, (uint32_t)((k - 1) * PERIOD));
            MS_CHECK(r.kind == MS_NODE_RX_SPEED && ms_e2e_accepted(r.e2e) && r.proto == MS_PROTO_E_RANGE && !r.used);
            ms_msg_demand d = { MS_DEMAND_FRACTION, MS_MAP_LINEAR, 0, R.seq++ };
            MS_CHECK_EQ_INT(ms_proto_encode_demand(&d, R.dctr++, &f), MS_PROTO_OK);
            ms_hal_can_send(&R.plant, &f);
        }
        node_cycle();
        plant_collect();
        MS_CHECK_MSG(R.status.state == MS_NODE_SAFE, "case %u: state %u", c, (unsigned)R.status.state);
        MS_CHECK(R.status.core_status & core_bit[c < 2 ? 0 : 1]);
        MS_CHECK_EQ_INT(R.status.faults, MS_FLT_SPEED_INVALID);
        MS_CHECK_EQ_INT(ms_node_counts(&R.node)->speed_invalid, 1);
        MS_CHECK_EQ_INT(ms_node_counts(&R.node)->speed_used, 5);
        run_normal(1, &k);
        MS_CHECK_EQ_INT(R.status.state, MS_NODE_ACTIVE);
        MS_CHECK_EQ_INT(R.status.faults, 0);
    }
}

static void test_caller_events_in_status(void)
{
    rig_init();
    unsigned k = 0;
    run_normal(2, &k);
    ms_node_note_overrun(&R.node);
    ms_node_note_tx_failure(&R.node);
    ms_node_note_bus_error(&R.node);
    run_normal(1, &k);
    MS_CHECK_EQ_INT(R.status.faults, MS_FLT_OVERRUN | MS_FLT_TX | MS_FLT_BUS);
    MS_CHECK_EQ_INT(R.status.overruns, 1);
    for (int i = 0; i < 300; i++)
        ms_node_note_overrun(&R.node);
    run_normal(1, &k);
    MS_CHECK_EQ_INT(R.status.overruns, 255);  /* saturates */
}

static void test_ignores_foreign_frames(void)
{
    rig_init();
    ms_can_frame f = { 0x123, 8, 0, { 0 }, 0 };
    ms_node_rx_result r = ms_node_rx(&R.node, &f, 0);
    MS_CHECK_EQ_INT(r.kind, MS_NODE_RX_IGNORED);
    f.id = MS_ID_DEMAND;
    f.flags = MS_CAN_FLAG_EXTENDED;
    MS_CHECK_EQ_INT(ms_node_rx(&R.node, &f, 0).kind, MS_NODE_RX_IGNORED);
    f.flags = 0;
    r = ms_node_rx(&R.node, &f, 0);
    MS_CHECK(r.kind == MS_NODE_RX_DEMAND && r.e2e == MS_E2E_WRONG_CRC && !r.used);
    MS_CHECK_EQ_INT(ms_node_counts(&R.node)->rx_ignored, 2);
}

/* Heartbeats on their period grid, with the node stepped on a jittery clock
 * as steerd does it (each step at its wake-up time, 0..4 ms after the 10 ms
 * deadline): every interval within one node period of 100 ms, and the n-th
 * heartbeat within one node period of n * 100 ms after the first (no drift).
 * Timing from the last send instead drifts by up to a period per heartbeat. */
static void test_heartbeat_on_period_grid(void)
{
    ms_node n;
    MS_CHECK_EQ_INT(ms_node_init(&n, &ms_cfg_original, &ms_steer_params_default, &ms_node_cfg_default), MS_NODE_OK);
    const uint32_t hb_period = ms_node_cfg_default.heartbeat_period_us;
    uint32_t lcg = 12345u, first = 0, last = 0, worst_dev = 0, worst_drift = 0;
    unsigned beats = 0;
    for (uint32_t k = 0; k < 3000; k++) {
        lcg = lcg * 1664525u + 1013904223u;
        uint32_t t = k * PERIOD + (lcg >> 8) % 4000u;
        ms_can_frame out[MS_NODE_MAX_TX];
        size_t m = ms_node_step(&n, t, out);
        for (size_t i = 0; i < m; i++) {
            if (out[i].id != MS_ID_HEARTBEAT)
                continue;
            if (beats == 0) {
                first = t;
            } else {
                uint32_t iv = t - last;
                uint32_t dev = iv > hb_period ? iv - hb_period : hb_period - iv;
                uint32_t nominal = first + beats * hb_period;
                uint32_t drift = t > nominal ? t - nominal : nominal - t;
                if (dev > worst_dev)
                    worst_dev = dev;
                if (drift > worst_drift)
                    worst_drift = drift;
            }
            last = t;
            beats++;
        }
    }
    MS_CHECK_EQ_INT(beats, 300);  /* 30 s at 100 ms */
    MS_CHECK_MSG(worst_dev < PERIOD, "a heartbeat interval is %u us off its 100 ms", (unsigned)worst_dev);
    MS_CHECK_MSG(worst_drift < PERIOD, "heartbeats drift %u us off the grid", (unsigned)worst_drift);

    /* A pause of the caller (350 ms without a step): one heartbeat on the next
     * step, then a grid from there, not a burst of the missed ones. */
    uint32_t t = 3000u * PERIOD + 350000u;
    unsigned in_burst = 0;
    for (uint32_t k = 0; k < 3; k++, t += PERIOD) {
        ms_can_frame out[MS_NODE_MAX_TX];
        size_t m = ms_node_step(&n, t, out);
        for (size_t i = 0; i < m; i++)
            in_burst += out[i].id == MS_ID_HEARTBEAT;
    }
    MS_CHECK_EQ_INT(in_burst, 1);
}

static void test_init_errors(void)
{
    ms_node n;
    ms_steer_cfg bad = ms_cfg_original;
    bad.n_axles = 0;
    MS_CHECK_EQ_INT(ms_node_init(&n, &bad, &ms_steer_params_default, &ms_node_cfg_default), MS_NODE_E_CONFIG);
    ms_steer_params p = ms_steer_params_default;
    p.step_us = 0;
    MS_CHECK_EQ_INT(ms_node_init(&n, &ms_cfg_original, &p, &ms_node_cfg_default), MS_NODE_E_PARAMS);
    ms_node_cfg nc = ms_node_cfg_default;
    nc.max_delta = 0;
    MS_CHECK_EQ_INT(ms_node_init(&n, &ms_cfg_original, &ms_steer_params_default, &nc), MS_NODE_E_NODE_CFG);
}

int main(void)
{
    MS_RUN(test_startup_is_init);
    MS_RUN(test_lockstep_matches_direct_core);
    MS_RUN(test_corrupted_demand_is_not_used);
    MS_RUN(test_repeated_demand_rejected);
    MS_RUN(test_out_of_range_demand_rejected);
    MS_RUN(test_angle_beyond_vehicle_limit_discarded);
    MS_RUN(test_silence_reaches_safe_within_two_periods);
    MS_RUN(test_stale_survives_clock_wrap);
    MS_RUN(test_speed_invalid_is_safe);
    MS_RUN(test_speed_out_of_range_is_safe);
    MS_RUN(test_caller_events_in_status);
    MS_RUN(test_ignores_foreign_frames);
    MS_RUN(test_heartbeat_on_period_grid);
    MS_RUN(test_init_errors);
    return ms_test_finish();
}
