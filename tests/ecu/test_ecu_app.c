/* test_ecu_app.c - the production image's period loop (targets/ecu/ecu_app.c)
 * over the real bxCAN driver on the register model, against a reference node.
 *
 * Per period the test puts an E2E-protected demand and speed frame (and a
 * frame of a foreign ID) on the modelled bus, lets the RX interrupt run, calls
 * ecu_app_period(), then lets the bus complete mailbox after mailbox (TX
 * interrupts refill from the driver's queue).  What reaches the bus must be
 * exactly the frames a reference ms_node produces from the same frames at the
 * same times, in order: all of them, although a period's 5-6 frames exceed the
 * 3 mailboxes.  Then bus-off, TX loss and an overrun must show up in the next
 * status frame that reaches the bus.
 */
#include <stdint.h>
#include <string.h>

#include "bxcan/ms_bxcan.h"
#include "bxcan_model.h"
#include "ecu_app.h"
#include "ecu_config.h"
#include "ms_node.h"
#include "ms_proto.h"
#include "ms_steer.h"
#include "ms_test.h"

static uint64_t clock_us;
static ms_hal_status t_now(void *ctx, uint64_t *out)
{
    (void)ctx;
    *out = clock_us;
    return MS_HAL_OK;
}
static int depth;
static void t_lock(void *ctx) { (void)ctx; depth++; }
static void t_unlock(void *ctx) { (void)ctx; depth--; }

static ms_bxcan dev;
static ms_can_frame rx_ring[32], tx_queue[16];
static ecu_app app;
static ms_node ref;

static void service_irqs(void)
{
    for (int guard = 0; guard < 8; ++guard) {
        bool any = false;
        if (bxcan_model_irq_rx0()) { ms_bxcan_isr_rx0(&dev); any = true; }
        if (bxcan_model_irq_tx()) { ms_bxcan_isr_tx(&dev); any = true; }
        if (bxcan_model_irq_sce()) { ms_bxcan_isr_sce(&dev); any = true; }
        if (!any)
            return;
    }
}

/* The bus sends whatever is pending, mailbox by mailbox, until all are empty. */
static void bus_drain(void)
{
    for (int round = 0; round < 64; ++round) {
        bool pending = false;
        for (unsigned m = 0; m < 3u; ++m) {
            if (!(g_bxcan_model.regs.TSR & MS_BXCAN_TSR_TME(m))) {
                bxcan_model_tx_complete(m, true);
                service_irqs();
                pending = true;
            }
        }
        if (!pending)
            return;
    }
}

static ms_hal hal;
static ms_q16_t speed_q16 = 4 * MS_Q16_ONE;   /* the speed frames' value */

static void setup_with(const ms_steer_params *par)
{
    bxcan_model_reset();
    clock_us = 1u;
    depth = 0;
    ms_bxcan_config c;
    memset(&c, 0, sizeof c);
    c.pclk_hz = 42000000u;
    c.bitrate = 500000u;
    c.sample_point_permille = 875u;
    c.n_filter_banks = 14u;
    c.tx_timeout_us = ms_steer_params_default.step_us;
    c.enable_irqs = true;
    c.now_us = t_now;
    c.irq_lock = t_lock;
    c.irq_unlock = t_unlock;
    MS_CHECK_EQ_INT(ms_bxcan_init(&dev, &g_bxcan_model.regs, &c, rx_ring, 32), MS_HAL_OK);
    MS_CHECK_EQ_INT(ms_bxcan_set_tx_queue(&dev, tx_queue, 16), MS_HAL_OK);
    hal.ops = &ms_bxcan_hal_ops;
    hal.ctx = &dev;
    const uint32_t ids[2] = { MS_ID_DEMAND, MS_ID_SPEED };
    MS_CHECK_EQ_INT(ms_hal_can_set_filters(&hal, ids, 2), MS_HAL_OK);
    MS_CHECK_EQ_INT(ecu_app_init(&app, &ms_cfg_original, par, &ms_node_cfg_default), MS_NODE_OK);
    MS_CHECK_EQ_INT(ms_node_init(&ref, &ms_cfg_original, par, &ms_node_cfg_default), MS_NODE_OK);
}

static void setup(void)
{
    speed_q16 = 4 * MS_Q16_ONE;
    setup_with(&ms_steer_params_default);
}

/* Put period k's demand and speed on the bus 2 ms before the step at now. */
static void inputs(uint32_t k, uint32_t now, bool feed_ref)
{
    const int32_t phase = (int32_t)(k % 100u) - 50;
    const ms_msg_demand d = { MS_DEMAND_FRACTION, MS_MAP_ACKERMANN,
                              (ms_q29_t)(phase * (MS_Q29_ONE / 64)), (uint16_t)k };
    const ms_msg_speed s = { true, speed_q16, (uint16_t)k };
    ms_can_frame fd, fs, foreign;
    MS_CHECK_EQ_INT(ms_proto_encode_demand(&d, (uint8_t)(k & 0xFu), &fd), MS_PROTO_OK);
    MS_CHECK_EQ_INT(ms_proto_encode_speed(&s, (uint8_t)(k & 0xFu), &fs), MS_PROTO_OK);
    memset(&foreign, 0, sizeof foreign);
    foreign.id = 0x555u;
    foreign.len = 8u;
    clock_us = now - 2000u;
    MS_CHECK_EQ_INT(bxcan_model_rx(&fd), 1);
    service_irqs();
    MS_CHECK_EQ_INT(bxcan_model_rx(&foreign), 0);   /* the filters keep it off the node */
    MS_CHECK_EQ_INT(bxcan_model_rx(&fs), 1);
    service_irqs();
    if (feed_ref) {
        (void)ms_node_rx(&ref, &fd, now - 2000u);
        (void)ms_node_rx(&ref, &fs, now - 2000u);
    }
}

static bool same_frame(const ms_can_frame *a, const ms_can_frame *b)
{
    return a->id == b->id && a->len == b->len && a->flags == b->flags &&
           memcmp(a->data, b->data, a->len) == 0;
}

static void test_period_matches_reference_node(void)
{
    setup();
    const uint32_t step = ms_steer_params_default.step_us;
    unsigned mismatches = 0, frames = 0;
    for (uint32_t k = 0; k < 300u; ++k) {
        const uint32_t now = (k + 1u) * step;
        inputs(k, now, true);
        clock_us = now;
        g_bxcan_model.n_sent = 0;
        const size_t n = ecu_app_period(&app, &hal, now, 1u, 32u);
        ms_can_frame want[MS_NODE_MAX_TX];
        const size_t nref = ms_node_step(&ref, now, want);
        bus_drain();
        MS_CHECK_EQ_INT(n, nref);
        MS_CHECK_EQ_INT(g_bxcan_model.n_sent, nref);
        for (size_t i = 0; i < nref && i < g_bxcan_model.n_sent; ++i) {
            if (!same_frame(&g_bxcan_model.sent[i], &want[i]) && mismatches++ == 0)
                MS_CHECK_MSG(false, "period %u frame %zu: id 0x%x on the bus, 0x%x expected",
                             (unsigned)k, i, (unsigned)g_bxcan_model.sent[i].id,
                             (unsigned)want[i].id);
        }
        frames += g_bxcan_model.n_sent;
    }
    MS_CHECK_EQ_INT(mismatches, 0);
    MS_CHECK(frames >= 300u * 5u);
    /* The node really steered: demands used, not in the safe state at the end. */
    MS_CHECK(ms_node_counts(&app.node)->demand_used >= 299u);
    MS_CHECK_EQ_INT(ms_node_output(&app.node)->status & MS_ST_SAFE, 0);
    MS_CHECK_EQ_INT(app.tx_failed, 0);
    MS_CHECK_EQ_INT(depth, 0);
    MS_CHECK_EQ_INT(g_bxcan_model.violations, 0);
}

/* The status frame among what reached the bus in this period. */
static bool bus_status(ms_msg_status *st)
{
    for (unsigned i = 0; i < g_bxcan_model.n_sent; ++i) {
        if (g_bxcan_model.sent[i].id == MS_ID_STATUS)
            return ms_proto_decode_status(&g_bxcan_model.sent[i], st) == MS_PROTO_OK;
    }
    return false;
}

static void test_faults_reach_the_status_frame(void)
{
    setup();
    const uint32_t step = ms_steer_params_default.step_us;
    uint32_t k = 0;
    for (; k < 5u; ++k) {
        const uint32_t now = (k + 1u) * step;
        inputs(k, now, false);
        clock_us = now;
        g_bxcan_model.n_sent = 0;
        (void)ecu_app_period(&app, &hal, now, 1u, 32u);
        bus_drain();
    }
    ms_msg_status st;
    MS_CHECK(bus_status(&st));
    MS_CHECK_EQ_INT(st.faults & (MS_FLT_BUS | MS_FLT_TX | MS_FLT_OVERRUN), 0);

    /* Bus-off for one period: nothing can be sent. */
    bxcan_model_set_errors(256u, 0u);
    service_irqs();
    uint32_t now = (k + 1u) * step;
    inputs(k++, now, false);
    clock_us = now;
    g_bxcan_model.n_sent = 0;
    const size_t produced = ecu_app_period(&app, &hal, now, 1u, 32u);
    MS_CHECK_EQ_INT(g_bxcan_model.n_sent, 0);
    MS_CHECK_EQ_INT(app.tx_failed, produced);
    /* Recovered: the driver starts the recovery sequence after its back-off
     * (10 ms), the controller completes it; the next period overran (2 ticks). */
    now = (k + 2u) * step;
    k++;
    inputs(k++, now, false);
    clock_us = now;
    ms_bxcan_poll(&dev);
    bxcan_model_set_errors(0u, 0u);
    ms_bxcan_poll(&dev);
    MS_CHECK_EQ_INT(ms_bxcan_link_state(&dev), MS_BXCAN_UP);
    g_bxcan_model.n_sent = 0;
    (void)ecu_app_period(&app, &hal, now, 2u, 32u);
    bus_drain();
    MS_CHECK(bus_status(&st));
    MS_CHECK_MSG((st.faults & MS_FLT_BUS) != 0u, "faults 0x%x: bus-off not reported", st.faults);
    MS_CHECK_MSG((st.faults & MS_FLT_TX) != 0u, "faults 0x%x: lost frames not reported", st.faults);
    MS_CHECK_MSG((st.faults & MS_FLT_OVERRUN) != 0u, "faults 0x%x: overrun not reported", st.faults);
    /* Event bits are latched for one status frame only. */
    now = (k + 1u) * step;
    inputs(k++, now, false);
    clock_us = now;
    g_bxcan_model.n_sent = 0;
    (void)ecu_app_period(&app, &hal, now, 1u, 32u);
    bus_drain();
    MS_CHECK(bus_status(&st));
    MS_CHECK_EQ_INT(st.faults & (MS_FLT_BUS | MS_FLT_TX | MS_FLT_OVERRUN | MS_FLT_ECU), 0);
    /* The image's degraded/restarted report (ecu_main.c notes it before the period). */
    now = (k + 1u) * step;
    inputs(k++, now, false);
    clock_us = now;
    g_bxcan_model.n_sent = 0;
    ms_node_note_ecu_fault(&app.node);
    (void)ecu_app_period(&app, &hal, now, 1u, 32u);
    bus_drain();
    MS_CHECK(bus_status(&st));
    MS_CHECK_MSG((st.faults & MS_FLT_ECU) != 0u, "faults 0x%x: ECU fault not reported", st.faults);
    MS_CHECK_EQ_INT(ms_node_counts(&app.node)->ecu_faults, 1);
    now = (k + 1u) * step;
    inputs(k++, now, false);
    clock_us = now;
    g_bxcan_model.n_sent = 0;
    (void)ecu_app_period(&app, &hal, now, 1u, 32u);
    bus_drain();
    MS_CHECK(bus_status(&st));
    MS_CHECK_EQ_INT(st.faults & MS_FLT_ECU, 0);
    MS_CHECK_EQ_INT(g_bxcan_model.violations, 0);
}

static void test_no_can_still_steps(void)
{
    MS_CHECK_EQ_INT(ecu_app_init(&app, &ms_cfg_original, &ms_steer_params_default,
                                 &ms_node_cfg_default), MS_NODE_OK);
    size_t produced = 0;
    for (uint32_t k = 0; k < 20u; ++k)
        produced += ecu_app_period(&app, NULL, (k + 1u) * ms_steer_params_default.step_us, 1u, 32u);
    MS_CHECK(produced >= 20u * 5u);
    MS_CHECK_EQ_INT(app.tx_failed, produced);
    MS_CHECK_EQ_INT(ms_node_counts(&app.node)->steps, 20);
    MS_CHECK(ms_node_output(&app.node)->status & MS_ST_SAFE);   /* no demand: safe state */
}

/* The image's built-in configuration: each strategy it can be built with is
 * the core's own parameter set (the one a node-configuration file naming it
 * gives steerd: tests/can/test_strategy_bus.c), and the image's period loop
 * runs it exactly as steerd's node does: at 80 km/h the counter- to in-phase
 * strategy steers the rear axles with the front, the locked one not at all. */
static void test_builtin_strategies(void)
{
    MS_CHECK(ecu_config_params_for(ECU_STRATEGY_FADE) == &ms_steer_params_default);
    MS_CHECK(ecu_config_params_for(ECU_STRATEGY_PHASE) == &ms_steer_params_phase);
    MS_CHECK(ecu_config_params_for(ECU_STRATEGY_LOCKED) == &ms_steer_params_locked);
    MS_CHECK(ecu_config_params_for(ECU_STRATEGY_COUNT) == NULL);
    MS_CHECK(ecu_config_params() == &ms_steer_params_default);   /* this build: ECU_STRATEGY=fade */
    MS_CHECK(ecu_config_steer() == &ms_cfg_original);
    for (unsigned id = 0; id < ECU_STRATEGY_COUNT; id++) {
        const ms_steer_params *par = ecu_config_params_for(id);
        MS_CHECK_EQ_INT(ms_steer_params_validate(par, NULL), MS_STEER_OK);
        speed_q16 = (ms_q16_t)(((int64_t)80 * 65536 * 1000 + 1800) / 3600);   /* 80 km/h */
        setup_with(par);
        const uint32_t step = par->step_us;
        unsigned mismatches = 0;
        for (uint32_t k = 0; k < 120u; ++k) {
            const uint32_t now = (k + 1u) * step;
            inputs(k, now, true);
            clock_us = now;
            g_bxcan_model.n_sent = 0;
            (void)ecu_app_period(&app, &hal, now, 1u, 32u);
            ms_can_frame want[MS_NODE_MAX_TX];
            const size_t nref = ms_node_step(&ref, now, want);
            bus_drain();
            MS_CHECK_EQ_INT(g_bxcan_model.n_sent, nref);
            for (size_t i = 0; i < nref && i < g_bxcan_model.n_sent; ++i)
                mismatches += !same_frame(&g_bxcan_model.sent[i], &want[i]);
        }
        MS_CHECK_EQ_INT(mismatches, 0);
        /* the last period's wheel frames on the bus: front and rear axle */
        ms_msg_wheel w1 = { 0 }, w4 = { 0 };
        uint8_t ax = 0;
        for (unsigned i = 0; i < g_bxcan_model.n_sent; ++i) {
            ms_msg_wheel w;
            if (ms_proto_decode_wheel(&g_bxcan_model.sent[i], &ax, &w) != MS_PROTO_OK)
                continue;
            if (ax == 0)
                w1 = w;
            if (ax == 3)
                w4 = w;
        }
        /* the last period's demand: (119 % 100 - 50) / 64, a right turn (the fronts may still be
         * slewing towards it; the small rear angles have arrived) */
        const ms_q29_t front = w1.angle_rad[MS_LEFT], rear = w4.angle_rad[MS_LEFT];
        MS_CHECK(front != 0);
        if (id == ECU_STRATEGY_PHASE)
            MS_CHECK_MSG(rear < 0, "phase: rear %d does not steer right with the right-turn demand", rear);
        else
            MS_CHECK_EQ_INT(rear, 0);
        MS_CHECK_EQ_INT(ms_node_output(&app.node)->rear_authority,
                        id == ECU_STRATEGY_PHASE ? -par->aws_inphase_gain : 0);
    }
    speed_q16 = 4 * MS_Q16_ONE;
}

int main(void)
{
    MS_RUN(test_period_matches_reference_node);
    MS_RUN(test_faults_reach_the_status_frame);
    MS_RUN(test_no_can_still_steps);
    MS_RUN(test_builtin_strategies);
    return ms_test_finish();
}
