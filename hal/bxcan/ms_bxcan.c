/* ms_bxcan.c - bxCAN driver (see ms_bxcan.h).
 *
 * Every register access goes through rd()/wr().  On the target they are plain
 * volatile accesses; the host test builds this same file with
 * -DMS_BXCAN_MODEL_IO so they call a register model that reacts to writes the
 * way the silicon does (INRQ -> INAK, TXRQ -> mailbox pending, RFOM -> FIFO
 * release, write-1-to-clear flags, write protection outside init mode).
 */
#include "ms_bxcan.h"

#include <stddef.h>

_Static_assert(offsetof(ms_bxcan_regs, BTR) == 0x01C, "BTR offset");
_Static_assert(offsetof(ms_bxcan_regs, tx) == 0x180, "TX mailbox offset");
_Static_assert(offsetof(ms_bxcan_regs, rx) == 0x1B0, "RX mailbox offset");
_Static_assert(offsetof(ms_bxcan_regs, FMR) == 0x200, "FMR offset");
_Static_assert(offsetof(ms_bxcan_regs, FS1R) == 0x20C, "FS1R offset");
_Static_assert(offsetof(ms_bxcan_regs, FFA1R) == 0x214, "FFA1R offset");
_Static_assert(offsetof(ms_bxcan_regs, FA1R) == 0x21C, "FA1R offset");
_Static_assert(offsetof(ms_bxcan_regs, filter) == 0x240, "filter bank offset");
_Static_assert(sizeof(ms_bxcan_regs) == 0x320, "register block size");

#if defined(MS_BXCAN_MODEL_IO)
uint32_t ms_bxcan_model_read(const volatile uint32_t *reg);
void ms_bxcan_model_write(volatile uint32_t *reg, uint32_t value);
static inline uint32_t rd(const volatile uint32_t *reg) { return ms_bxcan_model_read(reg); }
static inline void wr(volatile uint32_t *reg, uint32_t v) { ms_bxcan_model_write(reg, v); }
#else
static inline uint32_t rd(const volatile uint32_t *reg) { return *reg; }
static inline void wr(volatile uint32_t *reg, uint32_t v) { *reg = v; }
#endif

#define DEFAULT_INIT_TIMEOUT_US 2000u    /* 1000 bit times at 500 kbit/s */
#define DEFAULT_BACKOFF_MIN_US 10000u    /* one node period */
#define DEFAULT_BACKOFF_MAX_US 1280000u  /* 10 000 -> 1 280 000 in 7 doublings */
/* A wait ends on its time bound; this many register reads end it if the
 * clock stands still (a loop must be bounded whatever the clock does). */
#define WAIT_BACKSTOP_READS (1u << 20)
#define STD_ID_MAX 0x7FFu
#define EXT_ID_MAX 0x1FFFFFFFu

/* Keep the ring indices' stores ordered with the data stores around them
 * (single core: a compiler barrier suffices, the core does not reorder). */
static inline void compiler_barrier(void) { __asm__ volatile("" ::: "memory"); }

/* ---------------------------------------------------------------- timing */

ms_hal_status ms_bxcan_timing_compute(uint32_t pclk_hz, uint32_t bitrate,
                                      uint16_t sample_point_permille, ms_bxcan_timing *out)
{
    if (out == NULL || bitrate == 0u || pclk_hz == 0u || pclk_hz % bitrate != 0u ||
        sample_point_permille == 0u || sample_point_permille >= 1000u)
        return MS_HAL_EINVAL;
    const uint32_t tq_total = pclk_hz / bitrate;   /* brp * tq_per_bit */
    bool found = false;
    uint32_t best_err = UINT32_MAX;
    ms_bxcan_timing best = { 0, 0, 0, 0, 0 };
    /* More tq per bit first: finer sample-point placement, larger SJW range. */
    for (uint32_t ntq = 25u; ntq >= 8u; --ntq) {
        if (tq_total % ntq != 0u)
            continue;
        const uint32_t brp = tq_total / ntq;
        if (brp < 1u || brp > 1024u)
            continue;
        /* ts2 >= 2: one tq information-processing time after the sample point. */
        for (uint32_t ts2 = 2u; ts2 <= 8u; ++ts2) {
            const uint32_t ts1 = ntq - 1u - ts2;
            if (ts1 < 1u || ts1 > 16u)
                continue;
            const uint32_t sp = ((1u + ts1) * 1000u + ntq / 2u) / ntq;
            const uint32_t err = sp > sample_point_permille ? sp - sample_point_permille
                                                            : sample_point_permille - sp;
            if (err < best_err) {
                best_err = err;
                best.brp = (uint16_t)brp;
                best.ts1 = (uint8_t)ts1;
                best.ts2 = (uint8_t)ts2;
                /* The widest resynchronisation jump the controller allows
                 * (SJW <= 4 and <= TS2): the oscillator tolerance grows with it
                 * (ms_bxcan_timing_tolerance_ppm). */
                best.sjw = (uint8_t)(ts2 < 4u ? ts2 : 4u);
                best.sample_point_permille = (uint16_t)sp;
                found = true;
            }
        }
    }
    if (!found)
        return MS_HAL_EINVAL;
    *out = best;
    return MS_HAL_OK;
}

uint32_t ms_bxcan_timing_tolerance_ppm(const ms_bxcan_timing *t)
{
    /* ISO 11898-1 / Bosch (Hartwig, Bassemir, "The configuration of the CAN
     * bit timing"): df <= SJW / (20 NBT) and df <= min(PS1, PS2) / (2 (13 NBT - PS2)),
     * in tq.  bxCAN's TS1 holds the propagation and phase-1 segments; the
     * phase-1 share is taken as large as TS2 allows it (TS1 - PS1 is the
     * propagation segment, which at 500 kbit/s needs ~1 tq for 40 m of bus). */
    const uint32_t nbt = 1u + t->ts1 + t->ts2;
    const uint32_t ps2 = t->ts2;
    const uint32_t ps1 = t->ts1 > ps2 ? ps2 : t->ts1;
    const uint32_t c1 = (uint32_t)((uint64_t)t->sjw * 1000000u / (20u * nbt));
    const uint32_t c2 = (uint32_t)((uint64_t)(ps1 < ps2 ? ps1 : ps2) * 1000000u / (2u * (13u * nbt - ps2)));
    return c1 < c2 ? c1 : c2;
}

uint32_t ms_bxcan_btr_value(const ms_bxcan_timing *t)
{
    /* Every field holds value - 1 (RM0090, CAN_BTR). */
    return ((uint32_t)(t->sjw - 1u) & 0x3u) << 24 |
           ((uint32_t)(t->ts2 - 1u) & 0x7u) << 20 |
           ((uint32_t)(t->ts1 - 1u) & 0xFu) << 16 |
           ((uint32_t)(t->brp - 1u) & 0x3FFu);
}

/* ---------------------------------------------------------------- helpers */

static uint64_t now_or_zero(const ms_bxcan *dev)
{
    uint64_t t = 0;
    if (dev->cfg.now_us == NULL || dev->cfg.now_us(dev->cfg.clock_ctx, &t) != MS_HAL_OK)
        return 0;
    return t;
}

static uint32_t or_default(uint32_t v, uint32_t def) { return v != 0u ? v : def; }

/* Wait until (MSR & mask) == want, at most init_timeout_us of the config's clock. */
static bool wait_msr(ms_bxcan *dev, uint32_t mask, uint32_t want)
{
    const uint64_t timeout = or_default(dev->cfg.init_timeout_us, DEFAULT_INIT_TIMEOUT_US);
    const uint64_t t0 = now_or_zero(dev);
    for (uint32_t i = 0; i < WAIT_BACKSTOP_READS; ++i) {
        if ((rd(&dev->regs->MSR) & mask) == want)
            return true;
        if (now_or_zero(dev) - t0 > timeout)
            return (rd(&dev->regs->MSR) & mask) == want;
    }
    return false;
}

/* The next back-off: lo first, then doubling, never above hi. */
static uint32_t doubled(uint32_t cur, uint32_t lo, uint32_t hi)
{
    if (cur == 0u)
        return lo < hi ? lo : hi;
    return cur > hi / 2u ? hi : 2u * cur;
}

static uint32_t bank_mask(const ms_bxcan *dev)
{
    uint32_t m = 0;
    for (uint32_t b = 0; b < dev->cfg.n_filter_banks; ++b)
        m |= 1u << (dev->cfg.first_filter_bank + b);
    return m;
}

/* One 16-bit list-mode filter: STID[10:0] in bits 15:5, RTR = 0, IDE = 0. */
static uint32_t filter16(uint32_t id) { return (id & STD_ID_MAX) << 5; }

static void filters_write(ms_bxcan *dev, const uint32_t *ids, size_t n)
{
    ms_bxcan_regs *r = dev->regs;
    const uint32_t own = bank_mask(dev);
    wr(&r->FMR, rd(&r->FMR) | MS_BXCAN_FMR_FINIT);
    wr(&r->FA1R, rd(&r->FA1R) & ~own);
    uint32_t active = 0;
    if (n == 0u) {
        /* Accept all: one bank, 32-bit mask mode, mask 0. */
        const uint32_t b = dev->cfg.first_filter_bank;
        wr(&r->FM1R, rd(&r->FM1R) & ~(1u << b));
        wr(&r->FS1R, rd(&r->FS1R) | (1u << b));
        wr(&r->FFA1R, rd(&r->FFA1R) & ~(1u << b));
        wr(&r->filter[b].FR1, 0u);
        wr(&r->filter[b].FR2, 0u);
        active = 1u << b;
    } else {
        const size_t n_banks = (n + 3u) / 4u;
        for (size_t k = 0; k < n_banks; ++k) {
            const uint32_t b = dev->cfg.first_filter_bank + (uint32_t)k;
            uint32_t f[4];
            for (size_t j = 0; j < 4u; ++j) {
                const size_t i = 4u * k + j;
                /* Pad a partly used bank with its last ID: an unused slot
                 * must not match anything the list does not contain. */
                f[j] = filter16(ids[i < n ? i : n - 1u]);
            }
            wr(&r->FM1R, rd(&r->FM1R) | (1u << b));
            wr(&r->FS1R, rd(&r->FS1R) & ~(1u << b));
            wr(&r->FFA1R, rd(&r->FFA1R) & ~(1u << b));
            wr(&r->filter[b].FR1, f[0] | f[1] << 16);
            wr(&r->filter[b].FR2, f[2] | f[3] << 16);
            active |= 1u << b;
        }
    }
    wr(&r->FA1R, (rd(&r->FA1R) & ~own) | active);
    wr(&r->FMR, rd(&r->FMR) & ~MS_BXCAN_FMR_FINIT);
}

/* ---------------------------------------------------------------- API */

/* Hold the controller in init mode: recessive on the bus, whatever it was doing. */
static void enter_init(ms_bxcan *dev)
{
    wr(&dev->regs->MCR, rd(&dev->regs->MCR) | MS_BXCAN_MCR_INRQ);
}

/* The register sequence of an init attempt (the first one and every retry). */
static ms_hal_status hw_start(ms_bxcan *dev)
{
    ms_bxcan_regs *regs = dev->regs;
    dev->stats.init_attempts++;
    /* Leave sleep, request init mode, wait for the acknowledgement. */
    wr(&regs->MCR, (rd(&regs->MCR) & ~MS_BXCAN_MCR_SLEEP) | MS_BXCAN_MCR_INRQ);
    bool ok = wait_msr(dev, MS_BXCAN_MSR_INAK | MS_BXCAN_MSR_SLAK, MS_BXCAN_MSR_INAK);
    if (ok) {
        /* TXFP: request order; ABOM = 0: bus-off recovery is ours (back-off,
         * stale frames dropped first); NART = 0: automatic retransmission;
         * RFLM = 0: on overrun the newest frame wins (fresher control data);
         * DBF: freeze CAN while a debugger halts the core. */
        wr(&regs->MCR, MS_BXCAN_MCR_INRQ | MS_BXCAN_MCR_TXFP | MS_BXCAN_MCR_DBF);
        uint32_t btr = ms_bxcan_btr_value(&dev->timing);
        if (dev->cfg.loopback)
            btr |= MS_BXCAN_BTR_LBKM;
        if (dev->cfg.silent)
            btr |= MS_BXCAN_BTR_SILM;
        wr(&regs->BTR, btr);
        /* No LECIE: with no other node acknowledging, every retransmission is a
         * bus error, and an interrupt per attempt (about one per 0.25 ms at
         * 500 kbit/s) would only burn CPU; ms_bxcan_poll reads LEC each period. */
        wr(&regs->IER, dev->cfg.enable_irqs
                           ? (MS_BXCAN_IER_TMEIE | MS_BXCAN_IER_FMPIE0 | MS_BXCAN_IER_FOVIE0 |
                              MS_BXCAN_IER_EWGIE | MS_BXCAN_IER_EPVIE | MS_BXCAN_IER_BOFIE |
                              MS_BXCAN_IER_ERRIE)
                           : 0u);
        /* Arm last-error-code detection: software writes 7, hardware overwrites. */
        wr(&regs->ESR, MS_BXCAN_ESR_LEC);
        /* Normal mode: the controller joins once it sees 11 recessive bits. */
        wr(&regs->MCR, rd(&regs->MCR) & ~MS_BXCAN_MCR_INRQ);
        ok = wait_msr(dev, MS_BXCAN_MSR_INAK, 0u);
    }
    if (ok) {
        dev->state = MS_BXCAN_UP;
        dev->backoff_us = 0u;
        dev->esr_flags = 0u;
        return MS_HAL_OK;
    }
    /* Silent until the next attempt: a controller left half-way would join
     * the bus on its own once it saw 11 recessive bits. */
    enter_init(dev);
    dev->stats.init_failures++;
    dev->state = MS_BXCAN_DOWN;
    const uint32_t lo = or_default(dev->cfg.init_retry_min_us, DEFAULT_BACKOFF_MIN_US);
    const uint32_t hi = or_default(dev->cfg.init_retry_max_us, DEFAULT_BACKOFF_MAX_US);
    dev->backoff_us = doubled(dev->backoff_us, lo, hi);
    dev->action_at_us = now_or_zero(dev) + dev->backoff_us;
    return MS_HAL_EIO;
}

ms_hal_status ms_bxcan_init(ms_bxcan *dev, ms_bxcan_regs *regs, const ms_bxcan_config *cfg,
                            ms_can_frame *rx_ring, uint16_t rx_cap)
{
    if (dev == NULL || regs == NULL || cfg == NULL || rx_ring == NULL || rx_cap < 2u ||
        cfg->now_us == NULL || cfg->n_filter_banks == 0u ||
        (uint32_t)cfg->first_filter_bank + cfg->n_filter_banks > MS_BXCAN_N_FILTER_BANKS ||
        (cfg->init_retry_max_us != 0u && cfg->init_retry_max_us < cfg->init_retry_min_us) ||
        (cfg->busoff_backoff_max_us != 0u && cfg->busoff_backoff_max_us < cfg->busoff_backoff_min_us))
        return MS_HAL_EINVAL;
    ms_bxcan_timing t;
    if (ms_bxcan_timing_compute(cfg->pclk_hz, cfg->bitrate, cfg->sample_point_permille, &t) !=
        MS_HAL_OK)
        return MS_HAL_EINVAL;

    *dev = (ms_bxcan){ 0 };
    dev->regs = regs;
    dev->cfg = *cfg;
    dev->timing = t;
    dev->rx_ring = rx_ring;
    dev->rx_cap = rx_cap;
    dev->state = MS_BXCAN_DOWN;
    /* The filter bank registers need only FINIT, not init mode: accept-all
     * now, kept by every retry (ms_bxcan_set_filters replaces it). */
    filters_write(dev, NULL, 0);
    return hw_start(dev);
}

static void tx_lock(const ms_bxcan *dev)
{
    if (dev->cfg.enable_irqs && dev->cfg.irq_lock != NULL)
        dev->cfg.irq_lock(dev->cfg.clock_ctx);
}

static void tx_unlock(const ms_bxcan *dev)
{
    if (dev->cfg.enable_irqs && dev->cfg.irq_unlock != NULL)
        dev->cfg.irq_unlock(dev->cfg.clock_ctx);
}

static int free_mailbox(const ms_bxcan *dev)
{
    const uint32_t tsr = rd(&dev->regs->TSR);
    for (int m = 0; m < 3; ++m) {
        if (tsr & MS_BXCAN_TSR_TME((uint32_t)m))
            return m;
    }
    return -1;
}

static void mailbox_write(ms_bxcan *dev, unsigned m, const ms_can_frame *f, uint64_t queued_us)
{
    ms_bxcan_tx_mailbox *mb = &dev->regs->tx[m];
    uint32_t tir = (f->flags & MS_CAN_FLAG_EXTENDED) ? (f->id << 3) | MS_BXCAN_IR_IDE
                                                     : f->id << 21;
    if (f->flags & MS_CAN_FLAG_RTR)
        tir |= MS_BXCAN_IR_RTR;
    const uint8_t *d = f->data;
    wr(&mb->TIR, tir);   /* TXRQ still 0: the mailbox stays ours while it is filled */
    wr(&mb->TDTR, f->len);
    wr(&mb->TDLR, (uint32_t)d[0] | (uint32_t)d[1] << 8 | (uint32_t)d[2] << 16 | (uint32_t)d[3] << 24);
    wr(&mb->TDHR, (uint32_t)d[4] | (uint32_t)d[5] << 8 | (uint32_t)d[6] << 16 | (uint32_t)d[7] << 24);
    dev->tx_queued_us[m] = queued_us;
    wr(&mb->TIR, tir | MS_BXCAN_TIR_TXRQ);
}

/* Move queued frames into free mailboxes, oldest first.  Caller holds the
 * TX lock (or is the TX ISR). */
static void txq_drain(ms_bxcan *dev)
{
    while (dev->state == MS_BXCAN_UP && dev->txq_tail != dev->txq_head) {
        const int m = free_mailbox(dev);
        if (m < 0)
            return;
        const ms_can_frame *f = &dev->txq[dev->txq_tail];
        mailbox_write(dev, (unsigned)m, f, f->timestamp_us);
        dev->txq_tail = (uint16_t)((dev->txq_tail + 1u) % dev->txq_cap);
    }
}

ms_hal_status ms_bxcan_set_tx_queue(ms_bxcan *dev, ms_can_frame *queue, uint16_t cap)
{
    if (dev == NULL || queue == NULL || cap < 2u ||
        (dev->cfg.enable_irqs && (dev->cfg.irq_lock == NULL || dev->cfg.irq_unlock == NULL)))
        return MS_HAL_EINVAL;
    dev->txq = queue;
    dev->txq_cap = cap;
    dev->txq_head = 0u;
    dev->txq_tail = 0u;
    return MS_HAL_OK;
}

ms_hal_status ms_bxcan_send(ms_bxcan *dev, const ms_can_frame *f)
{
    if (dev == NULL || f == NULL || f->len > MS_CAN_MAX_DLC || (f->flags & MS_CAN_FLAG_ERROR) ||
        f->id > ((f->flags & MS_CAN_FLAG_EXTENDED) ? EXT_ID_MAX : STD_ID_MAX))
        return MS_HAL_EINVAL;
    if (dev->state != MS_BXCAN_UP || (rd(&dev->regs->ESR) & MS_BXCAN_ESR_BOFF)) {
        dev->err.tx_dropped++;
        return dev->state == MS_BXCAN_DOWN ? MS_HAL_EIO : MS_HAL_EBUSOFF;
    }
    const uint64_t now = now_or_zero(dev);
    ms_hal_status st = MS_HAL_OK;
    tx_lock(dev);
    const bool queue_empty = dev->txq == NULL || dev->txq_tail == dev->txq_head;
    const int m = queue_empty ? free_mailbox(dev) : -1;
    if (m >= 0) {
        mailbox_write(dev, (unsigned)m, f, now);
    } else if (dev->txq != NULL &&
               (uint16_t)((dev->txq_head + 1u) % dev->txq_cap) != dev->txq_tail) {
        ms_can_frame *q = &dev->txq[dev->txq_head];
        *q = *f;
        q->timestamp_us = now;   /* enqueue time, for the TX timeout */
        dev->txq_head = (uint16_t)((dev->txq_head + 1u) % dev->txq_cap);
        /* A mailbox may have freed between the check and now with its
         * interrupt already served: move on what fits. */
        txq_drain(dev);
    } else {
        st = MS_HAL_EBUSY;
    }
    tx_unlock(dev);
    if (st == MS_HAL_OK)
        dev->err.tx_frames++;
    else
        dev->err.tx_dropped++;
    return st;
}

ms_hal_status ms_bxcan_recv(ms_bxcan *dev, ms_can_frame *f)
{
    if (dev == NULL || f == NULL)
        return MS_HAL_EINVAL;
    const uint16_t tail = dev->rx_tail;
    if (tail == dev->rx_head)
        return MS_HAL_EMPTY;
    compiler_barrier();
    *f = dev->rx_ring[tail];
    compiler_barrier();
    dev->rx_tail = (uint16_t)((tail + 1u) % dev->rx_cap);
    dev->err.rx_frames++;
    return MS_HAL_OK;
}

ms_hal_status ms_bxcan_set_filters(ms_bxcan *dev, const uint32_t *ids, size_t n)
{
    if (dev == NULL || (n > 0u && ids == NULL) || n > 4u * (size_t)dev->cfg.n_filter_banks)
        return MS_HAL_EINVAL;
    for (size_t i = 0; i < n; ++i) {
        if (ids[i] > STD_ID_MAX)
            return MS_HAL_EINVAL;
    }
    filters_write(dev, ids, n);
    return MS_HAL_OK;
}

static void refresh_counters(ms_bxcan *dev, uint32_t esr)
{
    dev->err.tec = (uint8_t)(esr >> 16);
    dev->err.rec = (uint8_t)(esr >> 24);
}

ms_hal_status ms_bxcan_get_errors(ms_bxcan *dev, ms_hal_errors *out)
{
    if (dev == NULL || out == NULL)
        return MS_HAL_EINVAL;
    refresh_counters(dev, rd(&dev->regs->ESR));
    *out = dev->err;
    return MS_HAL_OK;
}

void ms_bxcan_isr_rx0(ms_bxcan *dev)
{
    ms_bxcan_regs *r = dev->regs;
    const uint64_t t = now_or_zero(dev);
    /* Bounded: the FIFO holds at most three frames; a fourth may land while
     * we drain, so allow one more round of the three. */
    for (unsigned i = 0; i < 6u; ++i) {
        const uint32_t rf = rd(&r->RF0R);
        if (rf & MS_BXCAN_RFR_FOVR) {
            dev->stats.hw_rx_overrun++;
            dev->err.rx_overflow++;
            wr(&r->RF0R, MS_BXCAN_RFR_FOVR);   /* write 1 to clear */
        }
        if ((rf & MS_BXCAN_RFR_FMP) == 0u)
            break;
        const ms_bxcan_rx_mailbox *mb = &r->rx[0];
        const uint32_t rir = rd(&mb->RIR);
        const uint32_t rdtr = rd(&mb->RDTR);
        const uint32_t lo = rd(&mb->RDLR), hi = rd(&mb->RDHR);
        wr(&r->RF0R, MS_BXCAN_RFR_RFOM);       /* release the output mailbox */
        const uint16_t head = dev->rx_head;
        const uint16_t next = (uint16_t)((head + 1u) % dev->rx_cap);
        if (next == dev->rx_tail) {
            dev->err.rx_overflow++;             /* ring full: drop the newest */
            continue;
        }
        ms_can_frame *f = &dev->rx_ring[head];
        const bool ext = (rir & MS_BXCAN_IR_IDE) != 0u;
        f->id = ext ? rir >> 3 : rir >> 21;
        f->flags = (uint8_t)((ext ? MS_CAN_FLAG_EXTENDED : 0u) |
                             ((rir & MS_BXCAN_IR_RTR) ? MS_CAN_FLAG_RTR : 0u));
        const uint32_t dlc = rdtr & 0xFu;
        f->len = (uint8_t)(dlc > MS_CAN_MAX_DLC ? MS_CAN_MAX_DLC : dlc);  /* DLC 9..15 mean 8 */
        for (unsigned b = 0; b < 4u; ++b) {
            f->data[b] = (uint8_t)(lo >> (8u * b));
            f->data[4u + b] = (uint8_t)(hi >> (8u * b));
        }
        f->timestamp_us = t;
        compiler_barrier();
        dev->rx_head = next;
    }
}

void ms_bxcan_isr_tx(ms_bxcan *dev)
{
    ms_bxcan_regs *r = dev->regs;
    const uint32_t tsr = rd(&r->TSR);
    uint32_t ack = 0;
    for (uint32_t m = 0; m < 3u; ++m) {
        if (!(tsr & MS_BXCAN_TSR_RQCP(m)))
            continue;
        const uint8_t bit = (uint8_t)(1u << m);
        /* An abort takes effect only if the frame was not (or not
         * successfully) on the bus: TXOK means it went out regardless. */
        if (tsr & MS_BXCAN_TSR_TXOK(m)) {
            dev->stats.tx_completed++;
            if (dev->abort_timeout & bit)
                dev->stats.tx_abort_too_late++;
            dev->busoff_consecutive = 0u;   /* the bus works: the next bus-off starts afresh */
        } else if (dev->abort_flush & bit) {
            dev->err.tx_dropped++;
            dev->stats.tx_flushed++;
        } else if (dev->abort_timeout & bit) {
            dev->err.tx_timeout++;
        }
        if (tsr & MS_BXCAN_TSR_ALST(m))
            dev->stats.tx_lost_arbitration++;
        if (tsr & MS_BXCAN_TSR_TERR(m))
            dev->stats.tx_error++;
        dev->abort_timeout &= (uint8_t)~bit;
        dev->abort_flush &= (uint8_t)~bit;
        ack |= MS_BXCAN_TSR_RQCP(m);
    }
    if (ack)
        wr(&r->TSR, ack);   /* RQCPx is write-1-to-clear and clears TXOK/ALST/TERR with it */
    if (dev->txq != NULL)
        txq_drain(dev);
}

/* Bus-off: every frame still waiting is stale by the time the controller is
 * back (128 x 11 recessive bits, plus our back-off): abort the mailboxes, drop
 * the queue, and schedule the recovery. */
static void enter_bus_off(ms_bxcan *dev)
{
    ms_bxcan_regs *r = dev->regs;
    const uint32_t tsr = rd(&r->TSR);
    uint32_t abort = 0;
    for (uint32_t m = 0; m < 3u; ++m) {
        if (!(tsr & MS_BXCAN_TSR_TME(m))) {
            abort |= MS_BXCAN_TSR_ABRQ(m);
            dev->abort_flush |= (uint8_t)(1u << m);
            dev->abort_timeout &= (uint8_t)~(1u << m);
        }
    }
    if (abort)
        wr(&r->TSR, abort);
    if (dev->txq != NULL) {
        const uint32_t n = ((uint32_t)dev->txq_head + dev->txq_cap - dev->txq_tail) % dev->txq_cap;
        dev->err.tx_dropped += n;
        dev->stats.tx_flushed += n;
        dev->txq_tail = dev->txq_head;
    }
    if (dev->busoff_consecutive < UINT16_MAX)
        dev->busoff_consecutive++;
    if (dev->cfg.busoff_max_consecutive != 0u &&
        dev->busoff_consecutive > dev->cfg.busoff_max_consecutive) {
        dev->state = MS_BXCAN_GAVE_UP;
        enter_init(dev);
        return;
    }
    const uint32_t lo = or_default(dev->cfg.busoff_backoff_min_us, DEFAULT_BACKOFF_MIN_US);
    const uint32_t hi = or_default(dev->cfg.busoff_backoff_max_us, DEFAULT_BACKOFF_MAX_US);
    dev->backoff_us = doubled(dev->busoff_consecutive == 1u ? 0u : dev->backoff_us, lo, hi);
    dev->action_at_us = now_or_zero(dev) + dev->backoff_us;
    dev->state = MS_BXCAN_BUS_OFF;
}

void ms_bxcan_isr_sce(ms_bxcan *dev)
{
    ms_bxcan_regs *r = dev->regs;
    /* Acknowledge first, then read: an event after the read raises ERRI (and
     * the interrupt) again instead of being cleared unseen. */
    wr(&r->MSR, MS_BXCAN_MSR_ERRI);
    const uint32_t esr = rd(&r->ESR);
    const uint32_t flags = esr & (MS_BXCAN_ESR_EWGF | MS_BXCAN_ESR_EPVF | MS_BXCAN_ESR_BOFF);
    const uint32_t rising = flags & ~dev->esr_flags;
    if (rising & MS_BXCAN_ESR_EWGF)
        dev->err.error_warning++;
    if (rising & MS_BXCAN_ESR_EPVF)
        dev->err.error_passive++;
    if (rising & MS_BXCAN_ESR_BOFF)
        dev->err.bus_off++;
    dev->esr_flags = flags;
    const uint32_t lec = (esr & MS_BXCAN_ESR_LEC) >> MS_BXCAN_ESR_LEC_SHIFT;
    if (lec != 0u && lec != 7u) {
        dev->err.error_frames++;
        wr(&r->ESR, MS_BXCAN_ESR_LEC);   /* re-arm: only LEC is writable */
    }
    refresh_counters(dev, esr);
    if ((flags & MS_BXCAN_ESR_BOFF) && dev->state == MS_BXCAN_UP)
        enter_bus_off(dev);
    else if (!(flags & MS_BXCAN_ESR_BOFF) && dev->state == MS_BXCAN_RECOVERING) {
        dev->state = MS_BXCAN_UP;
        dev->stats.busoff_recoveries++;
    }
}

static void tx_timeouts(ms_bxcan *dev)
{
    const uint64_t now = now_or_zero(dev);
    ms_bxcan_regs *r = dev->regs;
    /* Stale queued frames first: they are older than any later one. */
    while (dev->txq != NULL && dev->txq_tail != dev->txq_head &&
           now - dev->txq[dev->txq_tail].timestamp_us > dev->cfg.tx_timeout_us) {
        dev->txq_tail = (uint16_t)((dev->txq_tail + 1u) % dev->txq_cap);
        dev->err.tx_timeout++;
    }
    const uint32_t tsr = rd(&r->TSR);
    uint32_t abort = 0;
    for (uint32_t m = 0; m < 3u; ++m) {
        const uint8_t bit = (uint8_t)(1u << m);
        if ((tsr & MS_BXCAN_TSR_TME(m)) || ((dev->abort_timeout | dev->abort_flush) & bit))
            continue;   /* empty, or already being aborted */
        if (now - dev->tx_queued_us[m] > dev->cfg.tx_timeout_us) {
            /* Counted when the mailbox completes: the frame may still go out. */
            abort |= MS_BXCAN_TSR_ABRQ(m);
            dev->abort_timeout |= bit;
        }
    }
    if (abort)
        wr(&r->TSR, abort);
}

/* Start the bus-off recovery sequence: enter and leave init mode (ABOM = 0,
 * RM0090, bus-off recovery); the controller is back after 128 x 11 recessive bits. */
static void start_recovery(ms_bxcan *dev)
{
    ms_bxcan_regs *r = dev->regs;
    enter_init(dev);
    bool ok = wait_msr(dev, MS_BXCAN_MSR_INAK, MS_BXCAN_MSR_INAK);
    if (ok) {
        wr(&r->MCR, rd(&r->MCR) & ~MS_BXCAN_MCR_INRQ);
        ok = wait_msr(dev, MS_BXCAN_MSR_INAK, 0u);
    }
    if (ok) {
        dev->state = MS_BXCAN_RECOVERING;
    } else {
        /* Not even the handshake: retry like an init that failed. */
        (void)hw_start(dev);
    }
}

void ms_bxcan_poll(ms_bxcan *dev)
{
    const uint8_t st = dev->state;
    if (st == MS_BXCAN_GAVE_UP)
        return;
    /* The init retry and the recovery wait on the controller (up to twice
     * init_timeout_us): outside the lock, so interrupts are not held off that
     * long.  Neither races an interrupt body: the controller is in init mode
     * or bus-off, and the TX queue was emptied when it went down. */
    if (st == MS_BXCAN_DOWN) {
        if ((int64_t)(now_or_zero(dev) - dev->action_at_us) >= 0)
            (void)hw_start(dev);
        return;
    }
    /* Under the lock: the interrupt bodies below must not nest with themselves. */
    tx_lock(dev);
    ms_bxcan_isr_rx0(dev);
    ms_bxcan_isr_tx(dev);
    ms_bxcan_isr_sce(dev);
    if (dev->state == MS_BXCAN_UP && dev->cfg.tx_timeout_us != 0u)
        tx_timeouts(dev);
    tx_unlock(dev);
    if (dev->state == MS_BXCAN_BUS_OFF && (int64_t)(now_or_zero(dev) - dev->action_at_us) >= 0)
        start_recovery(dev);
}

/* ---------------------------------------------------------------- HAL ops */

static ms_hal_status op_now(void *ctx, uint64_t *out)
{
    const ms_bxcan *dev = ctx;
    if (out == NULL)
        return MS_HAL_EINVAL;
    return dev->cfg.now_us(dev->cfg.clock_ctx, out);
}
static ms_hal_status op_send(void *ctx, const ms_can_frame *f) { return ms_bxcan_send(ctx, f); }
static ms_hal_status op_recv(void *ctx, ms_can_frame *f) { return ms_bxcan_recv(ctx, f); }
static ms_hal_status op_filters(void *ctx, const uint32_t *ids, size_t n)
{
    return ms_bxcan_set_filters(ctx, ids, n);
}
static ms_hal_status op_errors(void *ctx, ms_hal_errors *out) { return ms_bxcan_get_errors(ctx, out); }
static ms_hal_status op_state(void *ctx, ms_can_state *out)
{
    const ms_bxcan *dev = ctx;
    if (out == NULL)
        return MS_HAL_EINVAL;
    const uint32_t esr = rd(&dev->regs->ESR);
    *out = (esr & MS_BXCAN_ESR_BOFF)   ? MS_CAN_BUS_OFF
           : (esr & MS_BXCAN_ESR_EPVF) ? MS_CAN_ERROR_PASSIVE
           : (esr & MS_BXCAN_ESR_EWGF) ? MS_CAN_ERROR_WARNING
                                       : MS_CAN_ERROR_ACTIVE;
    return MS_HAL_OK;
}
static ms_hal_status op_sleep(void *ctx, uint64_t t_us)
{
    const ms_bxcan *dev = ctx;
    if (dev->cfg.sleep_until_us == NULL)
        return MS_HAL_ENOTSUP;
    return dev->cfg.sleep_until_us(dev->cfg.clock_ctx, t_us);
}

/* mandatory operations, then the optional ones (no can_wait: the ECU's tick
 * drives the node, nothing waits on the bus) */
const ms_hal_ops ms_bxcan_hal_ops = {
    .now_us = op_now, .can_send = op_send, .can_recv = op_recv,
    .can_set_filters = op_filters, .can_get_errors = op_errors, .sleep_until_us = op_sleep,
    .can_wait = NULL, .can_state = op_state,
};
