/* test_runner.c - targets/node/ms_node_runner: the node period steerd and the
 * ECU image share, over the in-memory bus. */
#include <string.h>

#include "mem/ms_hal_mem.h"
#include "ms_node_runner.h"
#include "ms_test.h"

static ms_mem_bus bus;
static ms_hal plant, node_hal;
static ms_node_runner run;
static uint8_t dctr, sctr;
static uint16_t seq;

static void setup(void)
{
    ms_mem_bus_init(&bus);
    ms_mem_bus_add_node(&bus, &plant, NULL);
    ms_mem_bus_add_node(&bus, &node_hal, NULL);
    dctr = sctr = 0;
    seq = 0;
    MS_CHECK_EQ_INT(ms_node_runner_init(&run, &ms_cfg_original, &ms_steer_params_default, &ms_node_cfg_default),
                    MS_NODE_OK);
}

static void send_pair(void)
{
    ms_can_frame f;
    const ms_msg_speed s = { .valid = true, .speed_mps = 3 * 65536, .seq = seq };
    ms_proto_encode_speed(&s, sctr++, &f);
    ms_hal_can_send(&plant, &f);
    const ms_msg_demand d = { .kind = MS_DEMAND_FRACTION, .mapping = MS_MAP_ACKERMANN, .demand = MS_Q29_ONE / 4,
                              .seq = seq };
    seq++;
    ms_proto_encode_demand(&d, dctr++, &f);
    ms_hal_can_send(&plant, &f);
}

static unsigned sent_count;
static void count_sent(void *ctx, const ms_can_frame *f)
{
    (void)f;
    (void)ctx;
    sent_count++;
}

/* Lockstep receive stops at each demand frame; a period takes everything. */
static void test_receive_and_step(void)
{
    setup();
    ms_mem_bus_set_time(&bus, 1000);
    send_pair();
    send_pair();
    ms_node_runner_rx rx = ms_node_runner_receive(&run, &node_hal, 1000, 16, true);
    MS_CHECK_EQ_INT(rx.taken, 2);      /* speed, then the demand */
    MS_CHECK(rx.demand);
    MS_CHECK_EQ_INT(rx.demand_rx_us, 1000);
    sent_count = 0;
    const size_t n = ms_node_runner_step(&run, &node_hal, 1000, count_sent, NULL);
    MS_CHECK_EQ_INT(n, 6);             /* 4 wheel frames, status, first heartbeat */
    MS_CHECK_EQ_INT(sent_count, 6);
    MS_CHECK_EQ_INT(run.tx_sent, 6);
    MS_CHECK_EQ_INT(run.tx_failed, 0);
    MS_CHECK_EQ_INT(ms_node_output(&run.node)->status & MS_ST_SAFE, 0);
    rx = ms_node_runner_receive(&run, &node_hal, 1000, 16, false);
    MS_CHECK_EQ_INT(rx.taken, 2);
    MS_CHECK(!rx.demand);
    rx = ms_node_runner_receive(&run, &node_hal, 1000, 16, true);
    MS_CHECK_EQ_INT(rx.taken, 0);
    MS_CHECK_EQ_INT(run.rx_handled, 4);
    /* the budget bounds one call */
    send_pair();
    rx = ms_node_runner_receive(&run, &node_hal, 1000, 1, true);
    MS_CHECK(rx.taken == 1 && !rx.demand);
}

/* A time stamp after now (another clock) counts as now; none (0) as now. */
static void test_rx_time(void)
{
    ms_can_frame f;
    memset(&f, 0, sizeof f);
    f.timestamp_us = 5000;
    MS_CHECK_EQ_INT(ms_node_runner_rx_time(&f, 6000), 5000);
    MS_CHECK_EQ_INT(ms_node_runner_rx_time(&f, 4000), 4000);
    f.timestamp_us = 0;
    MS_CHECK_EQ_INT(ms_node_runner_rx_time(&f, 4000), 4000);
}

/* Refused frames, bus events and the controller state reach the node's status. */
static void test_faults_to_status(void)
{
    setup();
    ms_mem_bus_set_time(&bus, 1000);
    (void)ms_node_runner_step(&run, &node_hal, 1000, NULL, NULL);
    MS_CHECK(run.have_can_state);
    MS_CHECK_EQ_INT(run.can_state, MS_CAN_ERROR_ACTIVE);
    ms_mem_bus_inject_error(&bus, 1, MS_MEM_ERR_BUS_OFF);
    const size_t n = ms_node_runner_step(&run, &node_hal, 11000, NULL, NULL);
    MS_CHECK_EQ_INT(run.tx_failed, n);            /* bus-off: the HAL refuses every frame */
    MS_CHECK_EQ_INT(run.can_state, MS_CAN_BUS_OFF);
    ms_mem_bus_inject_error(&bus, 1, MS_MEM_ERR_RESTART);
    ms_can_frame out[MS_NODE_MAX_TX];
    const size_t k = ms_node_step(&run.node, 21000, out);
    ms_msg_status st;
    MS_CHECK(k >= 5 && ms_proto_decode_status(&out[4], &st) == MS_PROTO_OK);
    MS_CHECK(st.faults & MS_FLT_TX);
    MS_CHECK(st.faults & MS_FLT_BUS);
    /* no HAL at all: the node steps, every frame counts as refused */
    setup();
    const size_t m = ms_node_runner_step(&run, NULL, 1000, NULL, NULL);
    MS_CHECK_EQ_INT(run.tx_failed, m);
    MS_CHECK(!run.have_can_state);
}

int main(void)
{
    MS_RUN(test_receive_and_step);
    MS_RUN(test_rx_time);
    MS_RUN(test_faults_to_status);
    return ms_test_finish();
}
