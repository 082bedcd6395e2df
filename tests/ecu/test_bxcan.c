/* test_bxcan.c - the bxCAN driver against the register model (tests/ecu/bxcan_model.c).
 *
 * Checks what the driver writes (mode bits, bit timing, mailbox and filter
 * encoding, the order the silicon demands: no write the hardware would ignore)
 * and how it reacts when the model raises RX, TX-complete, error-warning,
 * error-passive, bus-off and bus errors.
 */
#include <stdint.h>
#include <string.h>

#include "bxcan_model.h"
#include "bxcan/ms_bxcan.h"
#include "ms_hal.h"
#include "ms_test.h"

static uint64_t clock_us;
static uint64_t clock_step_us;   /* added after every read: the driver's own waits take time */
static ms_hal_status test_now(void *ctx, uint64_t *out)
{
    (void)ctx;
    *out = clock_us;
    clock_us += clock_step_us;
    return MS_HAL_OK;
}

static ms_bxcan dev;
static ms_can_frame ring[8];

static ms_bxcan_config base_cfg(void)
{
    ms_bxcan_config c;
    memset(&c, 0, sizeof c);
    c.pclk_hz = 42000000u;
    c.bitrate = 500000u;
    c.sample_point_permille = 875u;
    c.first_filter_bank = 0u;
    c.n_filter_banks = 14u;
    c.tx_timeout_us = 0u;
    c.enable_irqs = true;
    c.now_us = test_now;
    return c;
}

static int start(const ms_bxcan_config *c)
{
    bxcan_model_reset();
    clock_us = 1000u;
    clock_step_us = 0u;
    return ms_bxcan_init(&dev, &g_bxcan_model.regs, c, ring, (uint16_t)(sizeof ring / sizeof ring[0]));
}

static ms_can_frame mkframe(uint32_t id, uint8_t flags, uint8_t len, uint8_t seed)
{
    ms_can_frame f;
    memset(&f, 0, sizeof f);
    f.id = id;
    f.flags = flags;
    f.len = len;
    for (unsigned i = 0; i < len; ++i)
        f.data[i] = (uint8_t)(seed + 17u * i);
    return f;
}

/* Service whatever interrupt lines the model raises, as the NVIC would. */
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

/* Reference search, written independently: every (brp, ts1, ts2) with the exact bitrate. */
static unsigned best_sp_error(uint32_t pclk, uint32_t rate, unsigned target)
{
    unsigned best = 10000u;
    for (uint32_t brp = 1; brp <= 1024u; ++brp)
        for (uint32_t ts1 = 1; ts1 <= 16u; ++ts1)
            for (uint32_t ts2 = 2; ts2 <= 8u; ++ts2) {
                const uint32_t n = 1u + ts1 + ts2;
                if (n < 8u || (uint64_t)brp * n * rate != pclk)
                    continue;
                const unsigned sp = (unsigned)(((1u + ts1) * 1000u + n / 2u) / n);
                const unsigned e = sp > target ? sp - target : target - sp;
                if (e < best)
                    best = e;
            }
    return best;
}

static void test_timing_500k_at_42mhz(void)
{
    ms_bxcan_timing t;
    MS_CHECK_EQ_INT(ms_bxcan_timing_compute(42000000u, 500000u, 875u, &t), MS_HAL_OK);
    MS_CHECK_EQ_INT(t.brp, 6);
    MS_CHECK_EQ_INT(t.ts1, 11);
    MS_CHECK_EQ_INT(t.ts2, 2);
    MS_CHECK_EQ_INT(t.sjw, 2);
    /* 87.5 % is not reachable from 42 MHz (84 tq-prescaler products): 12/14. */
    MS_CHECK_EQ_INT(t.sample_point_permille, 857);
    /* BTR: SJW-1 = 1 at bit 24, TS2-1 = 1 at bit 20, TS1-1 = 10 at bit 16, BRP-1 = 5. */
    MS_CHECK_EQ_INT(ms_bxcan_btr_value(&t), 0x011A0005);
    /* Tolerance: min(2 / (20 * 14), 2 / (2 * (13 * 14 - 2))) = min(7142, 5555) ppm:
     * a crystal's +-100 ppm (tolerance, temperature, ageing) with a margin of 50. */
    MS_CHECK_EQ_INT(ms_bxcan_timing_tolerance_ppm(&t), 5555);
    /* The HSI fallback (16 MHz, APB1 undivided): 87.5 % exactly, 16 tq, and
     * min(2 / 320, 2 / (2 * 206)) = 4854 ppm: less than the HSI's +-1 % at 25 C. */
    MS_CHECK_EQ_INT(ms_bxcan_timing_compute(16000000u, 500000u, 875u, &t), MS_HAL_OK);
    MS_CHECK_EQ_INT(t.brp, 2);
    MS_CHECK_EQ_INT(t.ts1, 13);
    MS_CHECK_EQ_INT(t.ts2, 2);
    MS_CHECK_EQ_INT(t.sjw, 2);
    MS_CHECK_EQ_INT(t.sample_point_permille, 875);
    MS_CHECK_EQ_INT(ms_bxcan_timing_tolerance_ppm(&t), 4854);
    MS_CHECK(ms_bxcan_timing_tolerance_ppm(&t) < 10000u);
    /* With SJW = 1 (the previous driver) the same 16 MHz timing tolerated
     * only 1 / 320 = 3125 ppm: condition 1 decided. */
    t.sjw = 1u;
    MS_CHECK_EQ_INT(ms_bxcan_timing_tolerance_ppm(&t), 3125);
}

static void test_timing_properties(void)
{
    const uint32_t clocks[] = { 8000000u, 16000000u, 24000000u, 36000000u, 42000000u,
                                45000000u, 48000000u, 50000000u, 80000000u };
    const uint32_t rates[] = { 125000u, 250000u, 500000u, 1000000u };
    const unsigned targets[] = { 750u, 800u, 875u };
    unsigned solved = 0;
    for (size_t c = 0; c < sizeof clocks / sizeof clocks[0]; ++c)
        for (size_t r = 0; r < sizeof rates / sizeof rates[0]; ++r)
            for (size_t s = 0; s < sizeof targets / sizeof targets[0]; ++s) {
                ms_bxcan_timing t;
                const ms_hal_status st = ms_bxcan_timing_compute(clocks[c], rates[r],
                                                                 (uint16_t)targets[s], &t);
                const unsigned ref = best_sp_error(clocks[c], rates[r], targets[s]);
                if (ref == 10000u) {
                    MS_CHECK_MSG(st == MS_HAL_EINVAL, "%u Hz / %u bit/s: no exact timing exists",
                                 (unsigned)clocks[c], (unsigned)rates[r]);
                    continue;
                }
                MS_CHECK_EQ_INT(st, MS_HAL_OK);
                if (st != MS_HAL_OK)
                    continue;
                solved++;
                const uint32_t n = 1u + t.ts1 + t.ts2;
                MS_CHECK_MSG((uint64_t)t.brp * n * rates[r] == clocks[c], "bitrate not exact");
                MS_CHECK(t.ts1 >= 1u && t.ts1 <= 16u && t.ts2 >= 2u && t.ts2 <= 8u && n >= 8u);
                MS_CHECK(t.sjw == (t.ts2 < 4u ? t.ts2 : 4u));
                const unsigned e = t.sample_point_permille > targets[s]
                                       ? t.sample_point_permille - targets[s]
                                       : targets[s] - t.sample_point_permille;
                MS_CHECK_MSG(e == ref, "%u Hz %u bit/s target %u: error %u, best possible %u",
                             (unsigned)clocks[c], (unsigned)rates[r], targets[s], e, ref);
            }
    MS_CHECK(solved > 50u);
    ms_bxcan_timing t;
    MS_CHECK_EQ_INT(ms_bxcan_timing_compute(42000000u, 470000u, 875u, &t), MS_HAL_EINVAL);
    MS_CHECK_EQ_INT(ms_bxcan_timing_compute(42000000u, 0u, 875u, &t), MS_HAL_EINVAL);
    MS_CHECK_EQ_INT(ms_bxcan_timing_compute(42000000u, 500000u, 1000u, &t), MS_HAL_EINVAL);
}

static void test_init_registers(void)
{
    const ms_bxcan_config c = base_cfg();
    MS_CHECK_EQ_INT(start(&c), MS_HAL_OK);
    const ms_bxcan_regs *r = &g_bxcan_model.regs;
    MS_CHECK_EQ_INT(r->MSR & (MS_BXCAN_MSR_INAK | MS_BXCAN_MSR_SLAK), 0);    /* normal mode */
    MS_CHECK(r->MCR & MS_BXCAN_MCR_TXFP);
    /* No automatic bus-off recovery: the driver's, with a back-off. */
    MS_CHECK(!(r->MCR & (MS_BXCAN_MCR_NART | MS_BXCAN_MCR_TTCM | MS_BXCAN_MCR_SLEEP |
                         MS_BXCAN_MCR_INRQ | MS_BXCAN_MCR_ABOM)));
    MS_CHECK_EQ_INT(r->BTR, 0x011A0005);
    const uint32_t want_ier = MS_BXCAN_IER_TMEIE | MS_BXCAN_IER_FMPIE0 | MS_BXCAN_IER_EWGIE |
                              MS_BXCAN_IER_EPVIE | MS_BXCAN_IER_BOFIE | MS_BXCAN_IER_ERRIE;
    MS_CHECK_EQ_INT(r->IER & want_ier, want_ier);
    MS_CHECK_EQ_INT(r->IER & MS_BXCAN_IER_LECIE, 0);
    MS_CHECK_EQ_INT(r->FMR & MS_BXCAN_FMR_FINIT, 0);
    MS_CHECK_EQ_INT(r->FA1R, 1);   /* one accept-all bank */
    MS_CHECK_EQ_INT(g_bxcan_model.violations, 0);
    /* Accept-all: standard, extended and remote frames all reach FIFO 0. */
    ms_can_frame a = mkframe(0x123, 0, 8, 1), b = mkframe(0x1ABCDEF0, MS_CAN_FLAG_EXTENDED, 3, 2);
    ms_can_frame rtr = mkframe(0x7FF, MS_CAN_FLAG_RTR, 0, 0);
    MS_CHECK_EQ_INT(bxcan_model_rx(&a), 1);
    MS_CHECK_EQ_INT(bxcan_model_rx(&b), 1);
    MS_CHECK_EQ_INT(bxcan_model_rx(&rtr), 1);

    ms_bxcan_config lb = base_cfg();
    lb.loopback = true;
    lb.silent = true;
    lb.enable_irqs = false;
    MS_CHECK_EQ_INT(start(&lb), MS_HAL_OK);
    MS_CHECK_EQ_INT(r->BTR, 0x011A0005u | MS_BXCAN_BTR_LBKM | MS_BXCAN_BTR_SILM);
    MS_CHECK_EQ_INT(r->IER, 0);
    MS_CHECK_EQ_INT(g_bxcan_model.violations, 0);
}

static void test_init_failures(void)
{
    ms_bxcan_config c = base_cfg();
    g_bxcan_model.stuck_init = true;
    MS_CHECK_EQ_INT(start(&c), MS_HAL_EIO);    /* bounded wait, then an error */
    g_bxcan_model.stuck_init = false;
    c.bitrate = 470000u;
    MS_CHECK_EQ_INT(start(&c), MS_HAL_EINVAL);
    c = base_cfg();
    c.now_us = NULL;
    MS_CHECK_EQ_INT(start(&c), MS_HAL_EINVAL);
    c = base_cfg();
    c.first_filter_bank = 20u;
    c.n_filter_banks = 14u;
    MS_CHECK_EQ_INT(start(&c), MS_HAL_EINVAL);
    c = base_cfg();
    bxcan_model_reset();
    MS_CHECK_EQ_INT(ms_bxcan_init(&dev, &g_bxcan_model.regs, &c, ring, 1u), MS_HAL_EINVAL);
}

static void test_send_encoding_and_mailboxes(void)
{
    const ms_bxcan_config c = base_cfg();
    MS_CHECK_EQ_INT(start(&c), MS_HAL_OK);
    const ms_can_frame f[4] = { mkframe(0x181, 0, 8, 10),
                                mkframe(0x18FF1234, MS_CAN_FLAG_EXTENDED, 5, 20),
                                mkframe(0x7FF, MS_CAN_FLAG_RTR, 2, 0),
                                mkframe(0x100, 0, 1, 30) };
    for (int i = 0; i < 3; ++i)
        MS_CHECK_EQ_INT(ms_bxcan_send(&dev, &f[i]), MS_HAL_OK);
    MS_CHECK_EQ_INT(ms_bxcan_send(&dev, &f[3]), MS_HAL_EBUSY);   /* all three pending */
    MS_CHECK_EQ_INT(g_bxcan_model.n_sent, 3);
    MS_CHECK_EQ_INT(g_bxcan_model.violations, 0);
    for (unsigned i = 0; i < 3u && i < g_bxcan_model.n_sent; ++i) {
        const ms_can_frame *s = &g_bxcan_model.sent[i];
        MS_CHECK_EQ_INT(s->id, f[i].id);
        MS_CHECK_EQ_INT(s->flags, f[i].flags);
        MS_CHECK_EQ_INT(s->len, f[i].len);
        MS_CHECK(memcmp(s->data, f[i].data, 8) == 0);
    }
    /* Raw encoding of mailbox 0: STID at bit 21, DLC, little-endian data words. */
    MS_CHECK_EQ_INT(g_bxcan_model.regs.tx[0].TIR, (0x181u << 21) | MS_BXCAN_TIR_TXRQ);
    MS_CHECK_EQ_INT(g_bxcan_model.regs.tx[0].TDTR & 0xF, 8);
    MS_CHECK_EQ_INT(g_bxcan_model.regs.tx[0].TDLR,
                    10u | (27u << 8) | (44u << 16) | ((uint32_t)61u << 24));
    MS_CHECK_EQ_INT(g_bxcan_model.regs.tx[1].TIR,
                    (0x18FF1234u << 3) | MS_BXCAN_IR_IDE | MS_BXCAN_TIR_TXRQ);

    /* TX complete on mailbox 1 raises the TX interrupt; the ISR acknowledges it. */
    bxcan_model_tx_complete(1, true);
    MS_CHECK(bxcan_model_irq_tx());
    service_irqs();
    MS_CHECK(!bxcan_model_irq_tx());
    MS_CHECK_EQ_INT(g_bxcan_model.regs.TSR & (MS_BXCAN_TSR_RQCP(1) | MS_BXCAN_TSR_TXOK(1)), 0);
    MS_CHECK_EQ_INT(dev.stats.tx_completed, 1);
    MS_CHECK_EQ_INT(ms_bxcan_send(&dev, &f[3]), MS_HAL_OK);      /* the freed mailbox */
    MS_CHECK_EQ_INT(g_bxcan_model.sent_mailbox[3], 1);
    bxcan_model_tx_complete(0, false);
    service_irqs();
    MS_CHECK_EQ_INT(dev.stats.tx_error, 1);

    ms_hal_errors e;
    MS_CHECK_EQ_INT(ms_bxcan_get_errors(&dev, &e), MS_HAL_OK);
    MS_CHECK_EQ_INT(e.tx_frames, 4);
    MS_CHECK_EQ_INT(e.tx_dropped, 1);
    MS_CHECK_EQ_INT(g_bxcan_model.violations, 0);

    /* Frames the controller cannot carry. */
    ms_can_frame bad = mkframe(0x800, 0, 8, 0);
    MS_CHECK_EQ_INT(ms_bxcan_send(&dev, &bad), MS_HAL_EINVAL);
    bad = mkframe(0x20000000u, MS_CAN_FLAG_EXTENDED, 8, 0);
    MS_CHECK_EQ_INT(ms_bxcan_send(&dev, &bad), MS_HAL_EINVAL);
    bad = mkframe(0x10, 0, 8, 0);
    bad.len = 9;
    MS_CHECK_EQ_INT(ms_bxcan_send(&dev, &bad), MS_HAL_EINVAL);
}

static void test_receive_via_interrupt(void)
{
    const ms_bxcan_config c = base_cfg();
    MS_CHECK_EQ_INT(start(&c), MS_HAL_OK);
    const ms_can_frame in[3] = { mkframe(0x101, 0, 8, 5), mkframe(0x1234567, MS_CAN_FLAG_EXTENDED, 4, 9),
                                 mkframe(0x055, MS_CAN_FLAG_RTR, 0, 0) };
    for (int i = 0; i < 3; ++i)
        MS_CHECK_EQ_INT(bxcan_model_rx(&in[i]), 1);
    MS_CHECK(bxcan_model_irq_rx0());
    clock_us = 777u;
    service_irqs();
    MS_CHECK(!bxcan_model_irq_rx0());
    MS_CHECK_EQ_INT(g_bxcan_model.fifo_n, 0);
    for (int i = 0; i < 3; ++i) {
        ms_can_frame out;
        MS_CHECK_EQ_INT(ms_bxcan_recv(&dev, &out), MS_HAL_OK);
        MS_CHECK_EQ_INT(out.id, in[i].id);
        MS_CHECK_EQ_INT(out.flags, in[i].flags);
        MS_CHECK_EQ_INT(out.len, in[i].len);
        MS_CHECK(memcmp(out.data, in[i].data, in[i].len) == 0);
        MS_CHECK_EQ_INT(out.timestamp_us, 777);
    }
    ms_can_frame out;
    MS_CHECK_EQ_INT(ms_bxcan_recv(&dev, &out), MS_HAL_EMPTY);
    ms_hal_errors e;
    MS_CHECK_EQ_INT(ms_bxcan_get_errors(&dev, &e), MS_HAL_OK);
    MS_CHECK_EQ_INT(e.rx_frames, 3);
    MS_CHECK_EQ_INT(e.rx_overflow, 0);
    MS_CHECK_EQ_INT(g_bxcan_model.violations, 0);
}

static void test_receive_overflows(void)
{
    const ms_bxcan_config c = base_cfg();
    MS_CHECK_EQ_INT(start(&c), MS_HAL_OK);
    /* Hardware overrun: four frames before the ISR runs. */
    for (uint8_t i = 0; i < 4u; ++i) {
        ms_can_frame f = mkframe(0x200u + i, 0, 1, i);
        MS_CHECK_EQ_INT(bxcan_model_rx(&f), i < 3u ? 1 : 2);
    }
    service_irqs();
    MS_CHECK_EQ_INT(g_bxcan_model.regs.RF0R & MS_BXCAN_RFR_FOVR, 0);  /* cleared by the driver */
    MS_CHECK_EQ_INT(dev.stats.hw_rx_overrun, 1);
    ms_can_frame out;
    uint32_t ids[3] = { 0, 0, 0 };
    for (int i = 0; i < 3; ++i) {
        MS_CHECK_EQ_INT(ms_bxcan_recv(&dev, &out), MS_HAL_OK);
        ids[i] = out.id;
    }
    MS_CHECK_EQ_INT(ids[2], 0x203);   /* RFLM = 0: the newest frame replaced the last */
    /* Ring overflow: 8 slots hold 7 frames; the 8th and later are dropped and counted. */
    for (uint8_t i = 0; i < 10u; ++i) {
        ms_can_frame f = mkframe(0x300u + i, 0, 1, i);
        MS_CHECK_EQ_INT(bxcan_model_rx(&f), 1);
        service_irqs();
    }
    unsigned got = 0;
    while (ms_bxcan_recv(&dev, &out) == MS_HAL_OK)
        got++;
    MS_CHECK_EQ_INT(got, 7);
    ms_hal_errors e;
    MS_CHECK_EQ_INT(ms_bxcan_get_errors(&dev, &e), MS_HAL_OK);
    MS_CHECK_EQ_INT(e.rx_overflow, 1 + 3);
    MS_CHECK_EQ_INT(g_bxcan_model.violations, 0);
}

static void test_filters(void)
{
    const ms_bxcan_config c = base_cfg();
    MS_CHECK_EQ_INT(start(&c), MS_HAL_OK);
    const uint32_t ids[5] = { 0x100, 0x101, 0x280, 0x7FF, 0x000 };
    MS_CHECK_EQ_INT(ms_bxcan_set_filters(&dev, ids, 5), MS_HAL_OK);
    MS_CHECK_EQ_INT(g_bxcan_model.violations, 0);
    MS_CHECK_EQ_INT(g_bxcan_model.regs.FA1R, 0x3);           /* two banks of 4 */
    MS_CHECK_EQ_INT(g_bxcan_model.regs.FM1R & 0x3, 0x3);     /* list mode */
    MS_CHECK_EQ_INT(g_bxcan_model.regs.FS1R & 0x3, 0x0);     /* 16-bit scale */
    MS_CHECK_EQ_INT(g_bxcan_model.regs.filter[0].FR1, (0x100u << 5) | (0x101u << 21));
    for (size_t i = 0; i < 5; ++i) {
        ms_can_frame f = mkframe(ids[i], 0, 2, 1);
        MS_CHECK_MSG(bxcan_model_rx(&f) == 1, "id 0x%x must pass", (unsigned)ids[i]);
        service_irqs();
    }
    const uint32_t other[] = { 0x102, 0x0FF, 0x281, 0x7FE, 0x001, 0x400 };
    for (size_t i = 0; i < sizeof other / sizeof other[0]; ++i) {
        ms_can_frame f = mkframe(other[i], 0, 2, 1);
        MS_CHECK_MSG(bxcan_model_rx(&f) == 0, "id 0x%x must be rejected", (unsigned)other[i]);
    }
    ms_can_frame ext = mkframe(0x100, MS_CAN_FLAG_EXTENDED, 2, 1);
    MS_CHECK_EQ_INT(bxcan_model_rx(&ext), 0);
    ms_can_frame ext_same_stid = mkframe(0x100u << 18, MS_CAN_FLAG_EXTENDED, 2, 1);
    MS_CHECK_EQ_INT(bxcan_model_rx(&ext_same_stid), 0);
    ms_can_frame rtr = mkframe(0x100, MS_CAN_FLAG_RTR, 0, 0);
    MS_CHECK_EQ_INT(bxcan_model_rx(&rtr), 0);

    /* Bad lists change nothing. */
    const uint32_t bad[2] = { 0x100, 0x800 };
    MS_CHECK_EQ_INT(ms_bxcan_set_filters(&dev, bad, 2), MS_HAL_EINVAL);
    uint32_t many[57];
    for (uint32_t i = 0; i < 57u; ++i)
        many[i] = i;
    MS_CHECK_EQ_INT(ms_bxcan_set_filters(&dev, many, 57), MS_HAL_EINVAL);
    MS_CHECK_EQ_INT(ms_bxcan_set_filters(&dev, many, 56), MS_HAL_OK);   /* 14 banks x 4 */
    MS_CHECK_EQ_INT(g_bxcan_model.regs.FA1R, 0x3FFF);
    ms_can_frame f55 = mkframe(55, 0, 1, 0), f56 = mkframe(56, 0, 1, 0);
    MS_CHECK_EQ_INT(bxcan_model_rx(&f55), 1);
    MS_CHECK_EQ_INT(bxcan_model_rx(&f56), 0);
    service_irqs();
    /* Back to accept-all. */
    MS_CHECK_EQ_INT(ms_bxcan_set_filters(&dev, NULL, 0), MS_HAL_OK);
    MS_CHECK_EQ_INT(bxcan_model_rx(&f56), 1);
    MS_CHECK_EQ_INT(g_bxcan_model.violations, 0);
}

static void test_error_states(void)
{
    const ms_bxcan_config c = base_cfg();
    MS_CHECK_EQ_INT(start(&c), MS_HAL_OK);
    ms_hal_errors e;
    bxcan_model_set_errors(100, 3);          /* error warning */
    MS_CHECK(bxcan_model_irq_sce());
    service_irqs();
    MS_CHECK(!bxcan_model_irq_sce());        /* ERRI acknowledged */
    bxcan_model_set_errors(130, 3);          /* error passive */
    service_irqs();
    MS_CHECK_EQ_INT(ms_bxcan_get_errors(&dev, &e), MS_HAL_OK);
    MS_CHECK_EQ_INT(e.error_warning, 1);
    MS_CHECK_EQ_INT(e.error_passive, 1);
    MS_CHECK_EQ_INT(e.bus_off, 0);
    MS_CHECK_EQ_INT(e.tec, 130);
    MS_CHECK_EQ_INT(e.rec, 3);

    bxcan_model_set_errors(256, 3);          /* bus-off */
    service_irqs();
    const ms_can_frame f = mkframe(0x10, 0, 1, 0);
    MS_CHECK_EQ_INT(ms_bxcan_send(&dev, &f), MS_HAL_EBUSOFF);
    MS_CHECK_EQ_INT(g_bxcan_model.n_sent, 0);
    MS_CHECK_EQ_INT(ms_bxcan_get_errors(&dev, &e), MS_HAL_OK);
    MS_CHECK_EQ_INT(e.bus_off, 1);
    MS_CHECK_EQ_INT(e.tx_dropped, 1);

    /* Recovery: requested by the poll after the back-off (10 ms), completed by
     * the controller (128 x 11 recessive bits); then a second bus-off. */
    clock_us += 10000u;
    ms_bxcan_poll(&dev);
    MS_CHECK_EQ_INT(ms_bxcan_send(&dev, &f), MS_HAL_EBUSOFF);   /* still recovering */
    bxcan_model_set_errors(0, 0);
    ms_bxcan_poll(&dev);
    MS_CHECK_EQ_INT(ms_bxcan_link_state(&dev), MS_BXCAN_UP);
    MS_CHECK_EQ_INT(dev.stats.busoff_recoveries, 1);
    MS_CHECK_EQ_INT(ms_bxcan_send(&dev, &f), MS_HAL_OK);
    bxcan_model_set_errors(300, 0);
    service_irqs();
    MS_CHECK_EQ_INT(ms_bxcan_get_errors(&dev, &e), MS_HAL_OK);
    MS_CHECK_EQ_INT(e.bus_off, 2);
    MS_CHECK_EQ_INT(e.error_passive, 2);
    MS_CHECK_EQ_INT(e.tx_dropped, 3);        /* two refused while off, one flushed at bus-off */

    /* A bus error: counted once, LEC re-armed to 7; a second poll counts nothing. */
    clock_us += 20000u;                      /* second consecutive bus-off: 20 ms back-off */
    ms_bxcan_poll(&dev);
    bxcan_model_set_errors(0, 0);
    ms_bxcan_poll(&dev);
    MS_CHECK_EQ_INT(ms_bxcan_link_state(&dev), MS_BXCAN_UP);
    bxcan_model_set_lec(3);                  /* acknowledgment error */
    MS_CHECK(!bxcan_model_irq_sce());        /* no interrupt per bus error (no LECIE) */
    ms_bxcan_poll(&dev);                     /* counted by the periodic poll */
    MS_CHECK_EQ_INT(ms_bxcan_get_errors(&dev, &e), MS_HAL_OK);
    MS_CHECK_EQ_INT(e.error_frames, 1);
    MS_CHECK_EQ_INT((g_bxcan_model.regs.ESR & MS_BXCAN_ESR_LEC) >> MS_BXCAN_ESR_LEC_SHIFT, 7);
    ms_bxcan_poll(&dev);
    MS_CHECK_EQ_INT(ms_bxcan_get_errors(&dev, &e), MS_HAL_OK);
    MS_CHECK_EQ_INT(e.error_frames, 1);
    MS_CHECK_EQ_INT(g_bxcan_model.violations, 0);
}

static void test_tx_timeout_abort(void)
{
    ms_bxcan_config c = base_cfg();
    c.tx_timeout_us = 5000u;
    MS_CHECK_EQ_INT(start(&c), MS_HAL_OK);
    const ms_can_frame f = mkframe(0x181, 0, 8, 1);
    MS_CHECK_EQ_INT(ms_bxcan_send(&dev, &f), MS_HAL_OK);
    clock_us += 5000u;
    ms_bxcan_poll(&dev);                      /* exactly at the limit: kept */
    MS_CHECK_EQ_INT(g_bxcan_model.aborted[0], 0);
    clock_us += 1u;
    ms_bxcan_poll(&dev);
    MS_CHECK_EQ_INT(g_bxcan_model.aborted[0], 1);
    MS_CHECK(g_bxcan_model.regs.TSR & MS_BXCAN_TSR_TME(0));
    ms_bxcan_poll(&dev);                      /* acknowledges the aborted mailbox */
    MS_CHECK_EQ_INT(g_bxcan_model.regs.TSR & MS_BXCAN_TSR_RQCP(0), 0);
    ms_hal_errors e;
    MS_CHECK_EQ_INT(ms_bxcan_get_errors(&dev, &e), MS_HAL_OK);
    MS_CHECK_EQ_INT(e.tx_timeout, 1);
    MS_CHECK_EQ_INT(dev.stats.tx_completed, 0);
    MS_CHECK_EQ_INT(g_bxcan_model.violations, 0);
}

static int lock_depth, lock_calls, lock_errors;
static void test_lock(void *ctx)
{
    (void)ctx;
    if (lock_depth++ != 0)
        lock_errors++;   /* never nested */
    lock_calls++;
}
static void test_unlock(void *ctx)
{
    (void)ctx;
    if (--lock_depth != 0)
        lock_errors++;
}

static void test_tx_queue_order(void)
{
    ms_bxcan_config c = base_cfg();
    static ms_can_frame q[8];
    MS_CHECK_EQ_INT(start(&c), MS_HAL_OK);
    MS_CHECK_EQ_INT(ms_bxcan_set_tx_queue(&dev, q, 8), MS_HAL_EINVAL);   /* irqs without a lock */
    c.irq_lock = test_lock;
    c.irq_unlock = test_unlock;
    MS_CHECK_EQ_INT(start(&c), MS_HAL_OK);
    MS_CHECK_EQ_INT(ms_bxcan_set_tx_queue(&dev, q, 1), MS_HAL_EINVAL);
    MS_CHECK_EQ_INT(ms_bxcan_set_tx_queue(&dev, q, 8), MS_HAL_OK);
    lock_calls = lock_errors = 0;
    /* 3 mailboxes + 7 queue slots accept 10 frames; the 11th is refused. */
    for (uint32_t i = 0; i < 10u; ++i) {
        const ms_can_frame f = mkframe(0x400u + i, 0, 8, (uint8_t)i);
        MS_CHECK_EQ_INT(ms_bxcan_send(&dev, &f), MS_HAL_OK);
    }
    const ms_can_frame extra = mkframe(0x4FF, 0, 1, 0);
    MS_CHECK_EQ_INT(ms_bxcan_send(&dev, &extra), MS_HAL_EBUSY);
    MS_CHECK_EQ_INT(g_bxcan_model.n_sent, 3);
    /* The bus completes one mailbox at a time, in an order unlike the mailbox
     * numbers; each TX interrupt moves the oldest queued frame on. */
    const unsigned order[3] = { 2, 0, 1 };
    for (unsigned round = 0; round < 6u; ++round) {
        for (unsigned k = 0; k < 3u; ++k) {
            bxcan_model_tx_complete(order[k], true);
            service_irqs();
        }
    }
    MS_CHECK_EQ_INT(g_bxcan_model.n_sent, 10);
    for (unsigned i = 0; i < g_bxcan_model.n_sent && i < 10u; ++i) {
        MS_CHECK_MSG(g_bxcan_model.sent[i].id == 0x400u + i, "request %u has id 0x%x", i,
                     (unsigned)g_bxcan_model.sent[i].id);
        MS_CHECK_EQ_INT(g_bxcan_model.sent[i].data[0], (uint8_t)i);
    }
    MS_CHECK_EQ_INT(dev.stats.tx_completed, 10);
    MS_CHECK(lock_calls >= 10);
    MS_CHECK_EQ_INT(lock_errors, 0);
    MS_CHECK_EQ_INT(lock_depth, 0);
    ms_hal_errors e;
    MS_CHECK_EQ_INT(ms_bxcan_get_errors(&dev, &e), MS_HAL_OK);
    MS_CHECK_EQ_INT(e.tx_frames, 10);
    MS_CHECK_EQ_INT(e.tx_dropped, 1);
    MS_CHECK_EQ_INT(g_bxcan_model.violations, 0);
}

static void test_tx_queue_timeout(void)
{
    ms_bxcan_config c = base_cfg();
    static ms_can_frame q[8];
    c.irq_lock = test_lock;
    c.irq_unlock = test_unlock;
    c.tx_timeout_us = 10000u;
    MS_CHECK_EQ_INT(start(&c), MS_HAL_OK);
    MS_CHECK_EQ_INT(ms_bxcan_set_tx_queue(&dev, q, 8), MS_HAL_OK);
    for (uint32_t i = 0; i < 5u; ++i) {
        const ms_can_frame f = mkframe(0x500u + i, 0, 2, (uint8_t)i);
        MS_CHECK_EQ_INT(ms_bxcan_send(&dev, &f), MS_HAL_OK);
    }
    clock_us += 10001u;   /* the bus was blocked for a whole period */
    ms_bxcan_poll(&dev);
    ms_bxcan_poll(&dev);  /* acknowledges the aborts; must not refill with stale frames */
    ms_hal_errors e;
    MS_CHECK_EQ_INT(ms_bxcan_get_errors(&dev, &e), MS_HAL_OK);
    MS_CHECK_EQ_INT(e.tx_timeout, 5);   /* 3 mailboxes aborted + 2 queued frames dropped */
    MS_CHECK_EQ_INT(g_bxcan_model.n_sent, 3);
    MS_CHECK_EQ_INT(g_bxcan_model.aborted[0] + g_bxcan_model.aborted[1] + g_bxcan_model.aborted[2], 3);
    /* A fresh frame goes straight out again. */
    const ms_can_frame f = mkframe(0x50F, 0, 2, 0);
    MS_CHECK_EQ_INT(ms_bxcan_send(&dev, &f), MS_HAL_OK);
    MS_CHECK_EQ_INT(g_bxcan_model.n_sent, 4);
    MS_CHECK_EQ_INT(g_bxcan_model.sent[3].id, 0x50F);
    MS_CHECK_EQ_INT(lock_errors, 0);
    MS_CHECK_EQ_INT(g_bxcan_model.violations, 0);
}

/* ---- issue 15: driver fixes, each shown to fail on the previous driver ---- */

/* An abort requested while the frame is on the bus takes effect only if the
 * transmission fails; a frame that went out is a completion, not a timeout. */
static void test_abort_of_a_frame_that_went_out(void)
{
    ms_bxcan_config c = base_cfg();
    c.tx_timeout_us = 5000u;
    MS_CHECK_EQ_INT(start(&c), MS_HAL_OK);
    const ms_can_frame f = mkframe(0x181, 0, 8, 1), g = mkframe(0x182, 0, 8, 2);
    MS_CHECK_EQ_INT(ms_bxcan_send(&dev, &f), MS_HAL_OK);
    MS_CHECK_EQ_INT(ms_bxcan_send(&dev, &g), MS_HAL_OK);
    bxcan_model_tx_start(0);                 /* f on the bus ... */
    bxcan_model_tx_start(1);                 /* ... and g (think: two attempts) */
    clock_us += 5001u;
    ms_bxcan_poll(&dev);                     /* both stale: aborts requested */
    bxcan_model_tx_complete(0, true);        /* f made it anyway */
    bxcan_model_tx_complete(1, false);       /* g failed: the abort ends it */
    service_irqs();
    ms_hal_errors e;
    MS_CHECK_EQ_INT(ms_bxcan_get_errors(&dev, &e), MS_HAL_OK);
    MS_CHECK_EQ_INT(dev.stats.tx_completed, 1);
    MS_CHECK_EQ_INT(e.tx_timeout, 1);         /* g only */
    MS_CHECK_EQ_INT(g_bxcan_model.aborted[1], 1);
    MS_CHECK_EQ_INT(g_bxcan_model.aborted[0], 0);
    MS_CHECK(!bxcan_model_irq_tx());
    MS_CHECK_EQ_INT(g_bxcan_model.violations, 0);
}

/* An error event between the driver's ESR read and its ERRI acknowledgement
 * must raise the interrupt again, not be lost. */
static int esr_hook_armed;
static void esr_hook(const volatile uint32_t *reg)
{
    if (esr_hook_armed && reg == &g_bxcan_model.regs.ESR) {
        esr_hook_armed = 0;
        bxcan_model_set_errors(300, 0);      /* bus-off, just after the read */
    }
}

static void test_sce_event_during_the_interrupt(void)
{
    const ms_bxcan_config c = base_cfg();
    MS_CHECK_EQ_INT(start(&c), MS_HAL_OK);
    bxcan_model_set_errors(100, 0);          /* error warning: SCE interrupt */
    g_bxcan_model.on_read = esr_hook;
    esr_hook_armed = 1;
    service_irqs();                          /* as the NVIC: run while the line is high */
    g_bxcan_model.on_read = NULL;
    MS_CHECK_EQ_INT(esr_hook_armed, 0);
    ms_hal_errors e;
    MS_CHECK_EQ_INT(ms_bxcan_get_errors(&dev, &e), MS_HAL_OK);
    MS_CHECK_EQ_INT(e.error_warning, 1);
    MS_CHECK_EQ_INT(e.bus_off, 1);           /* the event inside the ISR was not lost */
    MS_CHECK(!bxcan_model_irq_sce());
}

/* Frames queued before a bus-off are stale by the time the controller is
 * back: none may go out after the recovery. */
static void test_no_stale_frames_after_bus_off(void)
{
    ms_bxcan_config c = base_cfg();
    static ms_can_frame q[8];
    c.irq_lock = test_lock;
    c.irq_unlock = test_unlock;
    MS_CHECK_EQ_INT(start(&c), MS_HAL_OK);
    MS_CHECK_EQ_INT(ms_bxcan_set_tx_queue(&dev, q, 8), MS_HAL_OK);
    for (uint32_t i = 0; i < 5u; ++i) {
        const ms_can_frame f = mkframe(0x600u + i, 0, 2, (uint8_t)i);
        MS_CHECK_EQ_INT(ms_bxcan_send(&dev, &f), MS_HAL_OK);   /* 3 mailboxes + 2 queued */
    }
    bxcan_model_set_errors(300, 0);          /* bus-off */
    service_irqs();
    /* Recovery, however the driver schedules it: within 2 s of polling. */
    for (int k = 0; k < 200 && (g_bxcan_model.regs.ESR & MS_BXCAN_ESR_BOFF); ++k) {
        clock_us += 10000u;
        ms_bxcan_poll(&dev);
        bxcan_model_set_errors(0, 0);        /* the bus is quiet: recovery completes */
        service_irqs();
    }
    ms_bxcan_poll(&dev);
    MS_CHECK_EQ_INT(g_bxcan_model.regs.ESR & MS_BXCAN_ESR_BOFF, 0);
    const uint32_t tme = MS_BXCAN_TSR_TME(0) | MS_BXCAN_TSR_TME(1) | MS_BXCAN_TSR_TME(2);
    MS_CHECK_EQ_INT(g_bxcan_model.regs.TSR & tme, tme);       /* nothing left to transmit */
    MS_CHECK_EQ_INT(g_bxcan_model.n_sent, 3);                 /* no queued frame moved on */
    ms_hal_errors e;
    MS_CHECK_EQ_INT(ms_bxcan_get_errors(&dev, &e), MS_HAL_OK);
    MS_CHECK_EQ_INT(e.tx_dropped, 5);
    /* Fresh traffic flows again. */
    const ms_can_frame f = mkframe(0x6FF, 0, 1, 0);
    MS_CHECK_EQ_INT(ms_bxcan_send(&dev, &f), MS_HAL_OK);
    MS_CHECK_EQ_INT(g_bxcan_model.n_sent, 4);
    MS_CHECK_EQ_INT(g_bxcan_model.sent[3].id, 0x6FF);
    MS_CHECK_EQ_INT(lock_errors, 0);
    MS_CHECK_EQ_INT(g_bxcan_model.violations, 0);
}

/* Advance the clock towards `t` in 1 ms polls; true (and stop) as soon as the
 * driver tries to join the bus (leaves init mode: an init attempt or a
 * bus-off recovery). */
static bool poll_until(uint64_t t)
{
    const unsigned before = g_bxcan_model.init_leaves;
    while (clock_us < t) {
        clock_us = clock_us + 1000u < t ? clock_us + 1000u : t;
        ms_bxcan_poll(&dev);
        if (g_bxcan_model.init_leaves != before)
            return true;
    }
    return false;
}

/* Bus-off recovery is the driver's, with a doubling back-off (defaults:
 * 10 ms, capped at 1.28 s) and no automatic hardware recovery. */
static void test_bus_off_recovery_backs_off(void)
{
    const ms_bxcan_config c = base_cfg();
    MS_CHECK_EQ_INT(start(&c), MS_HAL_OK);
    MS_CHECK_EQ_INT(g_bxcan_model.regs.MCR & MS_BXCAN_MCR_ABOM, 0);
    uint64_t delay = 10000u;
    for (int k = 0; k < 10; ++k) {
        bxcan_model_set_errors(300, 0);
        service_irqs();
        const uint64_t t0 = clock_us;
        bxcan_model_set_errors(0, 0);        /* quiet bus: only a recovery request ends bus-off */
        MS_CHECK_MSG(!poll_until(t0 + delay - 1000u), "bus-off %d: recovery before %llu us", k,
                     (unsigned long long)delay);
        MS_CHECK_MSG(g_bxcan_model.regs.ESR & MS_BXCAN_ESR_BOFF, "bus-off %d: left without recovery", k);
        MS_CHECK_MSG(poll_until(t0 + delay + 1000u), "bus-off %d: no recovery after %llu us", k,
                     (unsigned long long)delay);
        bxcan_model_set_errors(0, 0);        /* the recovery sequence completes */
        ms_bxcan_poll(&dev);
        MS_CHECK_MSG(!(g_bxcan_model.regs.ESR & MS_BXCAN_ESR_BOFF), "bus-off %d: still off", k);
        delay = delay * 2u > 1280000u ? 1280000u : delay * 2u;
    }
    /* A frame that goes out resets the back-off. */
    const ms_can_frame f = mkframe(0x10, 0, 1, 0);
    MS_CHECK_EQ_INT(ms_bxcan_send(&dev, &f), MS_HAL_OK);
    bxcan_model_tx_complete(0, true);
    service_irqs();
    bxcan_model_set_errors(300, 0);
    service_irqs();
    const uint64_t t0 = clock_us;
    bxcan_model_set_errors(0, 0);
    MS_CHECK(poll_until(t0 + 11000u));
    ms_hal_errors e;
    MS_CHECK_EQ_INT(ms_bxcan_get_errors(&dev, &e), MS_HAL_OK);
    MS_CHECK_EQ_INT(e.bus_off, 11);
    MS_CHECK_EQ_INT(g_bxcan_model.violations, 0);
}

/* The init handshake waits a time (default 2 ms), not a number of reads:
 * bounded when each read is slow, not cut short when reads are fast. */
static void test_init_wait_is_time_based(void)
{
    const ms_bxcan_config c = base_cfg();
    g_bxcan_model.stuck_init = true;
    bxcan_model_reset();
    clock_us = 1000u;
    clock_step_us = 100u;                    /* each clock read 100 us later */
    MS_CHECK_EQ_INT(ms_bxcan_init(&dev, &g_bxcan_model.regs, &c, ring, 8), MS_HAL_EIO);
    MS_CHECK_MSG(g_bxcan_model.msr_reads <= 25u, "%u MSR reads in 2 ms at 100 us each",
                 g_bxcan_model.msr_reads);
    bxcan_model_reset();
    clock_us = 1000u;
    clock_step_us = 1u;
    const uint64_t t0 = clock_us;
    MS_CHECK_EQ_INT(ms_bxcan_init(&dev, &g_bxcan_model.regs, &c, ring, 8), MS_HAL_EIO);
    MS_CHECK_MSG(clock_us - t0 >= 2000u, "gave up after %llu us", (unsigned long long)(clock_us - t0));
    MS_CHECK_MSG(clock_us - t0 <= 2100u, "waited %llu us", (unsigned long long)(clock_us - t0));
    g_bxcan_model.stuck_init = false;
    clock_step_us = 0u;
}

/* A controller that does not come up is retried with a doubling back-off
 * (defaults 10 ms .. 1.28 s); the node keeps its device and gets CAN once it works. */
static void test_init_retried_with_back_off(void)
{
    const ms_bxcan_config c = base_cfg();
    g_bxcan_model.stuck_leave = true;        /* e.g. no transceiver: never 11 recessive bits */
    bxcan_model_reset();
    clock_us = 1000u;
    clock_step_us = 1u;                      /* each failed attempt waits its 2 ms */
    MS_CHECK_EQ_INT(ms_bxcan_init(&dev, &g_bxcan_model.regs, &c, ring, 8), MS_HAL_EIO);
    MS_CHECK_EQ_INT(g_bxcan_model.init_leaves, 1);
    const ms_can_frame f = mkframe(0x100, 0, 1, 0);
    MS_CHECK(ms_bxcan_send(&dev, &f) != MS_HAL_OK);
    uint64_t t = clock_us, delay = 10000u;
    for (unsigned k = 0; k < 9u; ++k) {
        MS_CHECK_MSG(!poll_until(t + delay - 1000u), "attempt %u before %llu us", k + 2u,
                     (unsigned long long)delay);
        MS_CHECK_MSG(poll_until(t + delay + 1000u), "no attempt %u after %llu us", k + 2u,
                     (unsigned long long)delay);
        t = clock_us;                        /* the next delay runs from this failure */
        delay = delay * 2u > 1280000u ? 1280000u : delay * 2u;
    }
    MS_CHECK_EQ_INT(g_bxcan_model.init_leaves, 10);
    MS_CHECK(g_bxcan_model.regs.MSR & MS_BXCAN_MSR_INAK);   /* silent (init mode) meanwhile */
    MS_CHECK(ms_bxcan_send(&dev, &f) != MS_HAL_OK);
    g_bxcan_model.stuck_leave = false;       /* the transceiver is powered */
    MS_CHECK(poll_until(t + delay + 1000u));
    MS_CHECK_EQ_INT(g_bxcan_model.regs.MSR & MS_BXCAN_MSR_INAK, 0);
    MS_CHECK_EQ_INT(ms_bxcan_send(&dev, &f), MS_HAL_OK);
    MS_CHECK_EQ_INT(g_bxcan_model.n_sent, 1);
    MS_CHECK_EQ_INT(dev.stats.init_attempts, 11);
    MS_CHECK_EQ_INT(dev.stats.init_failures, 10);
    MS_CHECK_EQ_INT(g_bxcan_model.violations, 0);
    clock_step_us = 0u;
}

/* With busoff_max_consecutive set, the driver stops recovering after that
 * many bus-offs in a row and holds the controller silent. */
static void test_bus_off_gives_up(void)
{
    ms_bxcan_config c = base_cfg();
    c.busoff_backoff_min_us = 5000u;
    c.busoff_backoff_max_us = 5000u;         /* constant back-off */
    c.busoff_max_consecutive = 2u;
    MS_CHECK_EQ_INT(start(&c), MS_HAL_OK);
    for (int k = 0; k < 2; ++k) {
        bxcan_model_set_errors(300, 0);
        service_irqs();
        const uint64_t t0 = clock_us;
        MS_CHECK(!poll_until(t0 + 4000u));
        MS_CHECK(poll_until(t0 + 6000u));
        bxcan_model_set_errors(0, 0);
        ms_bxcan_poll(&dev);
        MS_CHECK_EQ_INT(ms_bxcan_link_state(&dev), MS_BXCAN_UP);
    }
    bxcan_model_set_errors(300, 0);          /* the third in a row */
    service_irqs();
    MS_CHECK_EQ_INT(ms_bxcan_link_state(&dev), MS_BXCAN_GAVE_UP);
    MS_CHECK(!poll_until(clock_us + 2000000u));
    MS_CHECK(g_bxcan_model.regs.MSR & MS_BXCAN_MSR_INAK);   /* held in init mode */
    const ms_can_frame f = mkframe(0x10, 0, 1, 0);
    MS_CHECK_EQ_INT(ms_bxcan_send(&dev, &f), MS_HAL_EBUSOFF);
    /* A bad back-off range is refused. */
    c.busoff_backoff_max_us = 4000u;
    MS_CHECK_EQ_INT(start(&c), MS_HAL_EINVAL);
    MS_CHECK_EQ_INT(g_bxcan_model.violations, 0);
}

static void test_hal_ops_table(void)
{
    const ms_bxcan_config c = base_cfg();
    MS_CHECK_EQ_INT(start(&c), MS_HAL_OK);
    const ms_hal h = { &ms_bxcan_hal_ops, &dev };
    uint64_t t = 0;
    clock_us = 4242u;
    MS_CHECK_EQ_INT(ms_hal_now_us(&h, &t), MS_HAL_OK);
    MS_CHECK_EQ_INT(t, 4242);
    const uint32_t ids[1] = { 0x321 };
    MS_CHECK_EQ_INT(ms_hal_can_set_filters(&h, ids, 1), MS_HAL_OK);
    ms_can_frame f = mkframe(0x321, 0, 3, 7), g;
    MS_CHECK_EQ_INT(bxcan_model_rx(&f), 1);
    service_irqs();
    MS_CHECK_EQ_INT(ms_hal_can_recv(&h, &g), MS_HAL_OK);
    MS_CHECK_EQ_INT(g.id, 0x321);
    MS_CHECK_EQ_INT(ms_hal_can_recv(&h, &g), MS_HAL_EMPTY);
    MS_CHECK_EQ_INT(ms_hal_can_send(&h, &f), MS_HAL_OK);
    ms_hal_errors e;
    MS_CHECK_EQ_INT(ms_hal_can_get_errors(&h, &e), MS_HAL_OK);
    MS_CHECK_EQ_INT(e.tx_frames, 1);
    MS_CHECK_EQ_INT(ms_hal_sleep_until_us(&h, 10u), MS_HAL_ENOTSUP);
    bool readable = true;
    MS_CHECK_EQ_INT(ms_hal_can_wait(&h, 10u, &readable), MS_HAL_ENOTSUP);   /* the tick drives the ECU */
    /* the controller state straight from ESR */
    ms_can_state st = MS_CAN_BUS_OFF;
    MS_CHECK_EQ_INT(ms_hal_can_state(&h, &st), MS_HAL_OK);
    MS_CHECK_EQ_INT(st, MS_CAN_ERROR_ACTIVE);
    bxcan_model_set_errors(100, 3);
    ms_hal_can_state(&h, &st);
    MS_CHECK_EQ_INT(st, MS_CAN_ERROR_WARNING);
    bxcan_model_set_errors(130, 3);
    ms_hal_can_state(&h, &st);
    MS_CHECK_EQ_INT(st, MS_CAN_ERROR_PASSIVE);
    bxcan_model_set_errors(256, 3);
    ms_hal_can_state(&h, &st);
    MS_CHECK_EQ_INT(st, MS_CAN_BUS_OFF);
}

int main(void)
{
    MS_RUN(test_timing_500k_at_42mhz);
    MS_RUN(test_timing_properties);
    MS_RUN(test_init_registers);
    MS_RUN(test_init_failures);
    MS_RUN(test_send_encoding_and_mailboxes);
    MS_RUN(test_receive_via_interrupt);
    MS_RUN(test_receive_overflows);
    MS_RUN(test_filters);
    MS_RUN(test_error_states);
    MS_RUN(test_tx_timeout_abort);
    MS_RUN(test_tx_queue_order);
    MS_RUN(test_tx_queue_timeout);
    MS_RUN(test_hal_ops_table);
    MS_RUN(test_abort_of_a_frame_that_went_out);
    MS_RUN(test_sce_event_during_the_interrupt);
    MS_RUN(test_no_stale_frames_after_bus_off);
    MS_RUN(test_bus_off_recovery_backs_off);
    MS_RUN(test_init_wait_is_time_based);
    MS_RUN(test_init_retried_with_back_off);
    MS_RUN(test_bus_off_gives_up);
    return ms_test_finish();
}
