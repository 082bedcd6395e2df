/* test_busmon.c - the HIL bus monitor's checks can fail: they catch each kind
 * of bad wheel command and count safe-state entries right (runs natively, no CAN). */
#include <stdio.h>
#include <string.h>

#include "busmon_check.h"
#include "candump_line.h"
#include "ms_e2e.h"
#include "ms_proto.h"
#include "ms_steer.h"
#include "ms_test.h"

#define STEP_US 10000u

static ms_q29_t slew_step_q29(unsigned axle, unsigned side)
{
    /* slew (Q16 rad/s) * step (s) in Q29, rounded down to the wheel's bus grid. */
    int64_t q = (int64_t)ms_cfg_original.axle[axle].wheel[side].slew_limit_radps * 8192 * STEP_US / 1000000;
    return (ms_q29_t)(q / 128 * 128);
}

static void send_wheels(busmon *m, const ms_q29_t angle[MS_MAX_AXLES][2], uint8_t ctr)
{
    for (uint8_t a = 0; a < ms_cfg_original.n_axles; a++) {
        ms_msg_wheel w = { .demand_counter = ctr, .angle_rad = { angle[a][0], angle[a][1] } };
        ms_can_frame f;
        MS_CHECK(ms_proto_encode_wheel(a, &w, ctr, &f) == MS_PROTO_OK);
        busmon_frame(m, &f);
    }
}

/* Every wheel ramps at exactly its slew limit to 90 % of its mechanical limit and holds. */
static void ramp(busmon *m, int steps, double frac)
{
    ms_q29_t ang[MS_MAX_AXLES][2];
    memset(ang, 0, sizeof ang);
    for (int k = 0; k < steps; k++) {
        for (unsigned a = 0; a < ms_cfg_original.n_axles; a++)
            for (unsigned s = 0; s < 2; s++) {
                ms_q29_t lim = (ms_q29_t)(ms_cfg_original.axle[a].wheel[s].mech_limit_rad * frac);
                ms_q29_t next = ang[a][s] + slew_step_q29(a, s);
                ang[a][s] = next > lim ? lim : next;
            }
        send_wheels(m, (const ms_q29_t(*)[2])ang, (uint8_t)(k % 16));
    }
}

static void test_legal_ramp_passes(void)
{
    busmon m;
    busmon_init(&m, &ms_cfg_original, STEP_US);
    ramp(&m, 300, 0.9);
    MS_CHECK_EQ_INT(m.st.wheel, 300 * ms_cfg_original.n_axles);
    MS_CHECK_EQ_INT(m.st.limit_violations, 0);
    MS_CHECK_EQ_INT(m.st.slew_violations, 0);
    MS_CHECK_EQ_INT(m.st.wheel_bad_crc, 0);
    MS_CHECK_EQ_INT(m.st.wheel_bad_counter, 0);
    MS_CHECK(m.st.max_slew_ratio > 0.99 && m.st.max_slew_ratio <= 1.0);
    MS_CHECK(m.st.max_limit_ratio > 0.89 && m.st.max_limit_ratio < 0.91);
}

static void test_beyond_limit_caught(void)
{
    busmon m;
    busmon_init(&m, &ms_cfg_original, STEP_US);
    ramp(&m, 300, 1.0);
    MS_CHECK_EQ_INT(m.st.limit_violations, 0);
    /* One wheel 1000 bus LSBs beyond its limit, reached within its slew step. */
    ms_q29_t ang[MS_MAX_AXLES][2];
    memset(ang, 0, sizeof ang);
    for (unsigned a = 0; a < ms_cfg_original.n_axles; a++)
        for (unsigned s = 0; s < 2; s++) ang[a][s] = m.last_angle[a][s];
    ang[1][0] = ms_cfg_original.axle[1].wheel[0].mech_limit_rad + 128000;
    send_wheels(&m, (const ms_q29_t(*)[2])ang, 12);
    MS_CHECK_EQ_INT(m.st.limit_violations, 1);
    MS_CHECK_EQ_INT(m.st.slew_violations, 0);
    MS_CHECK(strstr(m.first_violation, "axle 2 wheel 0") != NULL);
}

static void test_slew_jump_caught(void)
{
    busmon m;
    busmon_init(&m, &ms_cfg_original, STEP_US);
    ms_q29_t ang[MS_MAX_AXLES][2];
    memset(ang, 0, sizeof ang);
    /* From the reset state, a first command twice the slew step. */
    ang[0][1] = 2 * slew_step_q29(0, 1);
    send_wheels(&m, (const ms_q29_t(*)[2])ang, 0);
    MS_CHECK_EQ_INT(m.st.slew_violations, 1);
    /* The same again is no step at all; then a negative jump of 3 steps. */
    send_wheels(&m, (const ms_q29_t(*)[2])ang, 1);
    MS_CHECK_EQ_INT(m.st.slew_violations, 1);
    ang[0][1] -= 3 * slew_step_q29(0, 1);
    send_wheels(&m, (const ms_q29_t(*)[2])ang, 2);
    MS_CHECK_EQ_INT(m.st.slew_violations, 2);
    MS_CHECK(m.st.max_slew_ratio > 2.9);
}

static void test_bad_crc_and_counter_caught(void)
{
    busmon m;
    busmon_init(&m, &ms_cfg_original, STEP_US);
    ms_msg_wheel w = { .demand_counter = 0, .angle_rad = { 0, 0 } };
    ms_can_frame f;
    MS_CHECK(ms_proto_encode_wheel(0, &w, 0, &f) == MS_PROTO_OK);
    busmon_frame(&m, &f);
    MS_CHECK(ms_proto_encode_wheel(0, &w, 1, &f) == MS_PROTO_OK);
    f.data[0] ^= 1u;
    busmon_frame(&m, &f);
    MS_CHECK(ms_proto_encode_wheel(0, &w, 5, &f) == MS_PROTO_OK);
    busmon_frame(&m, &f);
    MS_CHECK_EQ_INT(m.st.wheel_bad_crc, 1);
    MS_CHECK_EQ_INT(m.st.wheel_bad_counter, 1);
    /* A wheel frame for an axle the 4-axle vehicle does not have. */
    MS_CHECK(ms_proto_encode_wheel(5, &w, 0, &f) == MS_PROTO_OK);
    busmon_frame(&m, &f);
    MS_CHECK_EQ_INT(m.st.wheel_bad_axle, 1);
}

static void status(busmon *m, uint8_t state, uint8_t ctr)
{
    ms_msg_status s = { .state = state, .core_status = state == MS_NODE_SAFE ? MS_ST_SAFE : 0,
                        .faults = 0, .overruns = 0, .demand_seq = 0 };
    ms_can_frame f;
    MS_CHECK(ms_proto_encode_status(&s, ctr, &f) == MS_PROTO_OK);
    busmon_frame(m, &f);
}

static void demand(busmon *m, uint8_t ctr, bool good_crc)
{
    ms_msg_demand d = { .kind = MS_DEMAND_FRACTION, .mapping = MS_MAP_LINEAR, .demand = 0, .seq = ctr };
    ms_can_frame f;
    MS_CHECK(ms_proto_encode_demand(&d, ctr, &f) == MS_PROTO_OK);
    if (!good_crc) f.data[0] ^= 0x80u;
    busmon_frame(m, &f);
}

static void test_safe_entry_cycles(void)
{
    busmon m;
    busmon_init(&m, &ms_cfg_original, STEP_US);
    uint8_t c = 0;
    for (int k = 0; k < 10; k++) { demand(&m, (uint8_t)(k % 16), true); status(&m, MS_NODE_ACTIVE, c++ % 16); }
    /* Silence with one corrupted demand in it (does not count as a demand). */
    for (int k = 0; k < 6; k++) status(&m, MS_NODE_ACTIVE, c++ % 16);
    demand(&m, 3, false);
    status(&m, MS_NODE_ACTIVE, c++ % 16);
    status(&m, MS_NODE_SAFE, c++ % 16);
    status(&m, MS_NODE_SAFE, c++ % 16);
    MS_CHECK_EQ_INT(m.st.safe_entries, 1);
    /* 1 step using the last demand, 6 + 1 without, then the safe one. */
    MS_CHECK_EQ_INT(m.st.cycles_to_safe_last, 9);
    MS_CHECK_EQ_INT(m.st.demand_bad_crc, 1);
    demand(&m, 4, true);
    status(&m, MS_NODE_ACTIVE, c++ % 16);
    MS_CHECK_EQ_INT(m.st.safe_exits, 1);
    MS_CHECK_EQ_INT(m.st.status_bad_crc, 0);
}

/* A node that starts in the safe state (no demand yet) says nothing about its
 * reaction to silence: that entry is counted but not measured. */
static void test_safe_before_first_demand_not_measured(void)
{
    busmon m;
    busmon_init(&m, &ms_cfg_original, STEP_US);
    for (uint8_t c = 0; c < 12; c++) status(&m, MS_NODE_INIT, c);
    status(&m, MS_NODE_SAFE, 12);
    MS_CHECK_EQ_INT(m.st.safe_entries, 1);
    MS_CHECK_EQ_INT(m.st.cycles_to_safe_max, 0);
    demand(&m, 0, true);
    status(&m, MS_NODE_ACTIVE, 13);
    status(&m, MS_NODE_ACTIVE, 14);
    status(&m, MS_NODE_SAFE, 15);
    MS_CHECK_EQ_INT(m.st.safe_entries, 2);
    MS_CHECK_EQ_INT(m.st.cycles_to_safe_max, 3);
}

static void test_candump_parse(void)
{
    ms_can_frame f;
    MS_CHECK(candump_parse("(1797054706.893015) vcan0 123#DEADBEEF\n", &f));
    MS_CHECK_EQ_INT(f.id, 0x123);
    MS_CHECK_EQ_INT(f.len, 4);
    MS_CHECK_EQ_INT(f.data[3], 0xEF);
    MS_CHECK_EQ_INT(f.timestamp_us, 1797054706893015ull);
    MS_CHECK(candump_parse("(1.000001) vcan0 18DAF110#01", &f));
    MS_CHECK(f.flags & MS_CAN_FLAG_EXTENDED);
    MS_CHECK(candump_parse("(1.000001) vcan0 7FF#", &f) && f.len == 0);
    MS_CHECK(!candump_parse("(1.000001) vcan0 123#ABC", &f));
    MS_CHECK(!candump_parse("garbage", &f));
    MS_CHECK(!candump_parse("(1.0) vcan0 1234#00", &f));
}

int main(void)
{
    MS_RUN(test_legal_ramp_passes);
    MS_RUN(test_beyond_limit_caught);
    MS_RUN(test_slew_jump_caught);
    MS_RUN(test_bad_crc_and_counter_caught);
    MS_RUN(test_safe_entry_cycles);
    MS_RUN(test_safe_before_first_demand_not_measured);
    MS_RUN(test_candump_parse);
    return ms_test_finish();
}
