/* ms_bxcan.h - HAL for the bxCAN controller of STM32F2/F4/F7 (RM0090 chapter 32).
 *
 * The driver reaches the controller only through the `regs` pointer given at
 * init (CAN1 is at 0x40006400 on STM32F4), so the host test points it at a
 * register model.  Memory is the caller's (libcanard style): the receive ring
 * is a caller array, the device state a caller struct; no allocation, no globals.
 *
 * Operation: three TX mailboxes sent in request order (MCR.TXFP = 1, so frames
 * of one identifier - E2E sequence counters - never overtake each other);
 * receive FIFO 0 behind exact-ID list filters (16-bit list mode, 4 IDs per
 * bank); automatic retransmission, bounded by an optional per-frame TX timeout
 * that aborts a mailbox whose frame has gone stale.
 *
 * Link management is the driver's, driven by ms_bxcan_poll() and the time:
 *   - an init that fails (the controller never acknowledges init mode or never
 *     sees the 11 recessive bits it needs to join) leaves the device DOWN with
 *     the controller held in init mode (recessive, silent), and is retried
 *     after a back-off that doubles from init_retry_min_us to init_retry_max_us;
 *   - bus-off is not left automatically (MCR.ABOM = 0): every pending mailbox
 *     is aborted and the software queue dropped (those frames are stale by
 *     the time the controller is back), and the recovery sequence is started
 *     after a back-off that doubles with each bus-off not separated by a
 *     successful transmission (busoff_backoff_min_us .. busoff_backoff_max_us);
 *     after busoff_max_consecutive of them (if set) the driver gives up and
 *     holds the controller in init mode until ms_bxcan_init is called again;
 *   - every wait on the controller is bounded in time (init_timeout_us, read
 *     from the config's clock), with a backstop on the number of reads in
 *     case the clock stands still.
 *
 * Interrupts: call ms_bxcan_isr_rx0() from CAN1_RX0, ms_bxcan_isr_tx() from
 * CAN1_TX and ms_bxcan_isr_sce() from CAN1_SCE; or call ms_bxcan_poll()
 * periodically with interrupts off (cfg.enable_irqs = false).  The RX ring is
 * single-producer (ISR) / single-consumer (can_recv): safe on a single core
 * without locks.  Error counters written by the SCE ISR may be copied torn by
 * can_get_errors if it preempts the copy; each field is itself consistent.
 */
#ifndef MS_BXCAN_H
#define MS_BXCAN_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "ms_can_frame.h"
#include "ms_hal.h"

/* ---- Register block (RM0090 register map, offsets checked by static asserts in ms_bxcan.c) ---- */
typedef struct {
    volatile uint32_t TIR, TDTR, TDLR, TDHR;      /* TX mailbox: id, DLC, data low, data high */
} ms_bxcan_tx_mailbox;

typedef struct {
    volatile uint32_t RIR, RDTR, RDLR, RDHR;      /* RX FIFO output mailbox */
} ms_bxcan_rx_mailbox;

typedef struct {
    volatile uint32_t FR1, FR2;
} ms_bxcan_filter_bank;

#define MS_BXCAN_N_FILTER_BANKS 28u

typedef struct {
    volatile uint32_t MCR;     /* 0x000 master control */
    volatile uint32_t MSR;     /* 0x004 master status */
    volatile uint32_t TSR;     /* 0x008 transmit status */
    volatile uint32_t RF0R;    /* 0x00C receive FIFO 0 */
    volatile uint32_t RF1R;    /* 0x010 receive FIFO 1 */
    volatile uint32_t IER;     /* 0x014 interrupt enable */
    volatile uint32_t ESR;     /* 0x018 error status */
    volatile uint32_t BTR;     /* 0x01C bit timing */
    uint32_t reserved0[88];    /* 0x020 - 0x17F */
    ms_bxcan_tx_mailbox tx[3]; /* 0x180 */
    ms_bxcan_rx_mailbox rx[2]; /* 0x1B0 */
    uint32_t reserved1[12];    /* 0x1D0 - 0x1FF */
    volatile uint32_t FMR;     /* 0x200 filter master */
    volatile uint32_t FM1R;    /* 0x204 filter mode (1 = list) */
    uint32_t reserved2;
    volatile uint32_t FS1R;    /* 0x20C filter scale (1 = 32 bit) */
    uint32_t reserved3;
    volatile uint32_t FFA1R;   /* 0x214 filter FIFO assignment (0 = FIFO 0) */
    uint32_t reserved4;
    volatile uint32_t FA1R;    /* 0x21C filter activation */
    uint32_t reserved5[8];     /* 0x220 - 0x23F */
    ms_bxcan_filter_bank filter[MS_BXCAN_N_FILTER_BANKS]; /* 0x240 */
} ms_bxcan_regs;

/* Register bits used by the driver (and by the register model of the tests). */
#define MS_BXCAN_MCR_INRQ   (1u << 0)
#define MS_BXCAN_MCR_SLEEP  (1u << 1)
#define MS_BXCAN_MCR_TXFP   (1u << 2)
#define MS_BXCAN_MCR_RFLM   (1u << 3)
#define MS_BXCAN_MCR_NART   (1u << 4)
#define MS_BXCAN_MCR_AWUM   (1u << 5)
#define MS_BXCAN_MCR_ABOM   (1u << 6)
#define MS_BXCAN_MCR_TTCM   (1u << 7)
#define MS_BXCAN_MCR_RESET  (1u << 15)
#define MS_BXCAN_MCR_DBF    (1u << 16)
#define MS_BXCAN_MSR_INAK   (1u << 0)
#define MS_BXCAN_MSR_SLAK   (1u << 1)
#define MS_BXCAN_MSR_ERRI   (1u << 2)
#define MS_BXCAN_TSR_RQCP(m) (1u << (8u * (m)))
#define MS_BXCAN_TSR_TXOK(m) (2u << (8u * (m)))
#define MS_BXCAN_TSR_ALST(m) (4u << (8u * (m)))
#define MS_BXCAN_TSR_TERR(m) (8u << (8u * (m)))
#define MS_BXCAN_TSR_ABRQ(m) (0x80u << (8u * (m)))
#define MS_BXCAN_TSR_TME(m)  (1u << (26u + (m)))
#define MS_BXCAN_RFR_FMP    0x3u
#define MS_BXCAN_RFR_FULL   (1u << 3)
#define MS_BXCAN_RFR_FOVR   (1u << 4)
#define MS_BXCAN_RFR_RFOM   (1u << 5)
#define MS_BXCAN_IER_TMEIE  (1u << 0)
#define MS_BXCAN_IER_FMPIE0 (1u << 1)
#define MS_BXCAN_IER_FOVIE0 (1u << 3)
#define MS_BXCAN_IER_EWGIE  (1u << 8)
#define MS_BXCAN_IER_EPVIE  (1u << 9)
#define MS_BXCAN_IER_BOFIE  (1u << 10)
#define MS_BXCAN_IER_LECIE  (1u << 11)
#define MS_BXCAN_IER_ERRIE  (1u << 15)
#define MS_BXCAN_ESR_EWGF   (1u << 0)
#define MS_BXCAN_ESR_EPVF   (1u << 1)
#define MS_BXCAN_ESR_BOFF   (1u << 2)
#define MS_BXCAN_ESR_LEC_SHIFT 4u
#define MS_BXCAN_ESR_LEC    (7u << MS_BXCAN_ESR_LEC_SHIFT)
#define MS_BXCAN_BTR_LBKM   (1u << 30)
#define MS_BXCAN_BTR_SILM   (1u << 31)
#define MS_BXCAN_TIR_TXRQ   (1u << 0)
#define MS_BXCAN_IR_RTR     (1u << 1)   /* TIxR and RIxR */
#define MS_BXCAN_IR_IDE     (1u << 2)
#define MS_BXCAN_FMR_FINIT  (1u << 0)

/* ---- Bit timing ---- */
typedef struct {
    uint16_t brp;                 /* prescaler, 1..1024: tq = brp / pclk */
    uint8_t ts1;                  /* time segment 1 in tq (prop + phase 1), 1..16 */
    uint8_t ts2;                  /* time segment 2 in tq (phase 2), 2..8 */
    uint8_t sjw;                  /* resynchronisation jump width in tq, 1..4 (min(4, ts2)) */
    uint16_t sample_point_permille; /* (1 + ts1) / (1 + ts1 + ts2), rounded */
} ms_bxcan_timing;

/* Exact timing for `bitrate` from `pclk_hz` with the sample point nearest
 * `sample_point_permille` (ties: more tq per bit) and the widest SJW
 * (min(4, ts2)); EINVAL when no integer prescaler gives the bitrate exactly
 * with 8..25 tq per bit. */
ms_hal_status ms_bxcan_timing_compute(uint32_t pclk_hz, uint32_t bitrate,
                                      uint16_t sample_point_permille, ms_bxcan_timing *out);

/* The oscillator tolerance of a timing in ppm: the largest relative clock
 * error (each node's, against nominal) under which two nodes with this timing
 * still sample correctly, min of the two conditions of ISO 11898-1 (rounded
 * down).  docs/ecu.md shows the numbers for 42 MHz and 16 MHz. */
uint32_t ms_bxcan_timing_tolerance_ppm(const ms_bxcan_timing *t);

/* The BTR register value of a timing (mode bits LBKM/SILM not included). */
uint32_t ms_bxcan_btr_value(const ms_bxcan_timing *t);

/* ---- Device ---- */
typedef struct {
    uint32_t pclk_hz;             /* APB1 clock feeding the controller, e.g. 42 MHz */
    uint32_t bitrate;             /* e.g. 500000 */
    uint16_t sample_point_permille; /* target, e.g. 875 (CiA 301) */
    uint8_t first_filter_bank;    /* CAN1: 0; CAN2: FMR.CAN2SB */
    uint8_t n_filter_banks;       /* banks this instance owns (CAN1 with CAN2 present: 14) */
    uint32_t tx_timeout_us;       /* abort a frame not sent within this (0: never) */
    uint32_t init_timeout_us;     /* bound on each wait of the init handshake (0: 2000) */
    uint32_t init_retry_min_us;   /* first retry of a failed init after this (0: 10000) ... */
    uint32_t init_retry_max_us;   /* ... doubling up to this (0: 1280000) */
    uint32_t busoff_backoff_min_us; /* recovery from a first bus-off after this (0: 10000) ... */
    uint32_t busoff_backoff_max_us; /* ... doubling per consecutive bus-off up to this (0: 1280000) */
    uint16_t busoff_max_consecutive; /* give up after this many bus-offs with no frame sent
                                        in between (0: never give up) */
    bool enable_irqs;             /* program IER for RX0/TX/SCE interrupts */
    bool loopback;                /* BTR.LBKM (self test) */
    bool silent;                  /* BTR.SILM (listen only) */
    /* Mandatory clock (RX timestamps, TX timeouts): the board's monotonic time. */
    ms_hal_status (*now_us)(void *ctx, uint64_t *out_us);
    void *clock_ctx;
    /* Optional sleep for ms_bxcan_hal_ops.sleep_until_us (NULL: not supported). */
    ms_hal_status (*sleep_until_us)(void *ctx, uint64_t t_us);
    /* Critical section around the software TX queue against the TX interrupt
     * (e.g. save PRIMASK + cpsid i / restore).  Needed only with enable_irqs
     * and a TX queue; ctx is clock_ctx. */
    void (*irq_lock)(void *ctx);
    void (*irq_unlock)(void *ctx);
} ms_bxcan_config;

/* Driver statistics beyond ms_hal_errors. */
typedef struct {
    uint32_t tx_completed;        /* mailboxes that reported TXOK */
    uint32_t tx_lost_arbitration; /* completions with ALST (NART only; never with auto-retransmit) */
    uint32_t tx_error;            /* completions with TERR */
    uint32_t hw_rx_overrun;       /* FIFO 0 overruns flagged by the controller (FOVR0) */
    uint32_t tx_abort_too_late;   /* timeout aborts of frames that went out anyway (not timeouts) */
    uint32_t tx_flushed;          /* frames dropped at a bus-off (also in ms_hal_errors.tx_dropped) */
    uint32_t init_attempts;       /* init sequences run (the first and every retry) */
    uint32_t init_failures;       /* of which failed (EIO) */
    uint32_t busoff_recoveries;   /* recovery sequences that brought the controller back */
} ms_bxcan_stats;

/* Link state (ms_bxcan.state). */
typedef enum {
    MS_BXCAN_DOWN = 0,            /* init failed; retried after the back-off; controller silent */
    MS_BXCAN_UP,                  /* on the bus */
    MS_BXCAN_BUS_OFF,             /* bus-off; recovery starts after the back-off */
    MS_BXCAN_RECOVERING,          /* recovery sequence running (128 x 11 recessive bits) */
    MS_BXCAN_GAVE_UP              /* busoff_max_consecutive reached: silent until re-init */
} ms_bxcan_state;

typedef struct {
    ms_bxcan_regs *regs;
    ms_bxcan_config cfg;
    ms_bxcan_timing timing;
    ms_can_frame *rx_ring;        /* caller memory, rx_cap entries */
    uint16_t rx_cap;
    volatile uint16_t rx_head;    /* written by the RX ISR only */
    volatile uint16_t rx_tail;    /* written by can_recv only */
    uint32_t esr_flags;           /* last seen EWGF|EPVF|BOFF, for transition counting */
    volatile uint8_t state;       /* ms_bxcan_state; bus-off entry is set by the SCE ISR */
    uint8_t abort_timeout;        /* mailboxes (bit m) aborted for their TX timeout */
    uint8_t abort_flush;          /* mailboxes (bit m) aborted at a bus-off */
    uint16_t busoff_consecutive;  /* bus-offs since the last successful transmission */
    uint32_t backoff_us;          /* the current back-off (init retry or bus-off recovery) */
    uint64_t action_at_us;        /* when the next init retry / recovery is due */
    uint64_t tx_queued_us[3];     /* when each mailbox's frame was handed to send */
    ms_can_frame *txq;            /* optional software TX queue (caller memory), txq_cap entries */
    uint16_t txq_cap;
    uint16_t txq_head, txq_tail;  /* changed under irq_lock or in the TX ISR */
    ms_hal_errors err;
    ms_bxcan_stats stats;
} ms_bxcan;

/* Reset and configure the controller, install accept-all filtering, leave
 * init mode.  EINVAL: bad config or no exact timing (dev untouched); EIO: the
 * controller did not acknowledge init/normal mode within init_timeout_us: the
 * device is then DOWN (sends fail with EIO) and ms_bxcan_poll retries the init
 * with a back-off. */
ms_hal_status ms_bxcan_init(ms_bxcan *dev, ms_bxcan_regs *regs, const ms_bxcan_config *cfg,
                            ms_can_frame *rx_ring, uint16_t rx_cap);

/* Give the driver a software TX queue behind the three mailboxes (cap >= 2,
 * holds cap - 1 frames): send then queues when the mailboxes are busy and the
 * TX interrupt (or poll) moves queued frames on in order.  EINVAL when
 * interrupts are enabled without irq_lock/irq_unlock.  Call before traffic. */
ms_hal_status ms_bxcan_set_tx_queue(ms_bxcan *dev, ms_can_frame *queue, uint16_t cap);

/* Hand one frame to the controller: a free mailbox, else the TX queue (in
 * order: never ahead of queued frames).  EBUSY when mailboxes and queue are
 * full, EBUSOFF when the controller is bus-off, EINVAL for a bad frame.
 * Call from one context (thread mode), not from an interrupt handler. */
ms_hal_status ms_bxcan_send(ms_bxcan *dev, const ms_can_frame *frame);

/* Take the oldest received frame from the ring, or MS_HAL_EMPTY. */
ms_hal_status ms_bxcan_recv(ms_bxcan *dev, ms_can_frame *frame);

/* Accept only these standard IDs (list mode, 4 per bank); n = 0 accepts all.
 * EINVAL: an ID > 0x7FF or more IDs than 4 * n_filter_banks. */
ms_hal_status ms_bxcan_set_filters(ms_bxcan *dev, const uint32_t *ids, size_t n);

/* Refresh TEC/REC from ESR and copy the counters. */
ms_hal_status ms_bxcan_get_errors(ms_bxcan *dev, ms_hal_errors *out);

/* RX FIFO 0 interrupt body: move every pending frame into the ring. */
void ms_bxcan_isr_rx0(ms_bxcan *dev);

/* TX interrupt body: acknowledge completed mailboxes, count their outcome,
 * move queued frames into the free mailboxes. */
void ms_bxcan_isr_tx(ms_bxcan *dev);

/* Status-change/error interrupt body: count error-warning/passive/bus-off
 * transitions and bus errors, refresh TEC/REC.  The bus-error interrupt
 * (LECIE) is not enabled: bus errors are counted when this runs (SCE
 * interrupt or poll), at most one per run. */
void ms_bxcan_isr_sce(ms_bxcan *dev);

/* Everything the three ISRs do, plus dropping queued frames and aborting
 * mailboxes older than tx_timeout_us, the init retries and the bus-off
 * recovery when their back-off has run out; call once per period from thread
 * mode (also with interrupts enabled).  Bounded: at most one init sequence
 * (2 x init_timeout_us of waiting) per call. */
void ms_bxcan_poll(ms_bxcan *dev);

/* The link state (ms_bxcan_state). */
static inline ms_bxcan_state ms_bxcan_link_state(const ms_bxcan *dev)
{
    return (ms_bxcan_state)dev->state;
}

/* ms_hal_ops over a ms_bxcan (ctx = the ms_bxcan*): now_us and sleep_until_us
 * forward to the clock of the config, the CAN operations to the functions
 * above, can_state reads ESR (BOFF, EPVF, EWGF); no can_wait. */
extern const ms_hal_ops ms_bxcan_hal_ops;

#endif
