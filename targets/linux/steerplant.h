/* steerplant.h - the parts of build/steerplant (docs/hil.md).
 *
 *   steerplant.c      main: the command line (sim/ms_cli), the vehicle, the
 *                     steering configuration, the maneuver, the report
 *   steerplant_bus.c  the plant's steering provider: demand and speed frames
 *                     out (with the fault plan), wheel commands in; the local mode
 */
#ifndef STEERPLANT_H
#define STEERPLANT_H

#include <stdbool.h>
#include <stdint.h>

#include "linux/ms_hal_linux.h"
#include "ms_steer.h"

typedef enum { MODE_LOCKSTEP, MODE_REALTIME, MODE_LOCAL } plant_mode;

/* Fault injection settings. */
typedef struct {
    double drop_share, corrupt_share, repeat_share, skip_share;  /* each in [0, 1], sum <= 1 */
    unsigned skip_by;             /* counter jump of a skip fault, 2..15 */
    double delay_at_s, delay_ms;  /* from delay_at_s on, every frame sent delay_ms late */
    double silence_at_s, silence_ms;
    bool speed_too;               /* also fault the speed frames */
    uint64_t seed;
} plant_faults;

/* What was injected (printed as inj_* lines). */
typedef struct {
    uint32_t sent, dropped, corrupted, repeated, skipped, delayed, silent;
    uint32_t gap_pending;         /* 1 while the last frame was dropped or corrupted: the
                                     receiver sees that gap only with the next frame */
} inj_counts;

#define PEND_MAX 512

typedef struct {
    ms_can_frame f;
    uint64_t due_us;              /* wall time (relative to the start) to send at */
} pending_frame;

typedef struct {
    plant_mode mode;
    ms_linux_can can;             /* the SocketCAN HAL (hal/linux) */
    ms_hal hal;
    bool open;
    uint8_t n_axles;
    uint32_t period_us;           /* provider period (the maneuver's steer_period_us) */
    uint32_t wait_ms;             /* lockstep: per-step answer timeout */
    plant_faults flt;
    uint64_t rng;
    /* transmit side */
    uint16_t seq;
    uint8_t ctr[2];               /* next alive counter: [0] demand, [1] speed */
    uint8_t last_ctr[2];
    bool last_faulted[2];
    bool have_last[2];
    inj_counts inj[2];
    pending_frame pend[PEND_MAX];
    unsigned n_pend;
    uint64_t t0_us;               /* realtime: monotonic time of maneuver t = 0 */
    /* receive side */
    ms_steer_output out;          /* the commands applied (held) */
    uint32_t wheel_frames, status_frames, answers, missed_answers, bad_frames, answer_mismatch;
    uint32_t safe_entries, safe_exits, status_last_state, fault_bits_seen;
    bool status_seen;
    uint32_t provider_calls;
    /* local mode */
    ms_steer core;
    int err_rc;
    char err[200];
} plant;

/* The wall clock of the program (the HAL's clock: CLOCK_MONOTONIC), also
 * before and without a bus (the local mode's wall time). */
/* The program's wall clock (CLOCK_MONOTONIC), also without a bus. */
uint64_t mono_us(void);

/* Open ifname, install the receive filters of what steerd sends; 0, or -1 with p->err. */
int plant_open_can(plant *p, const char *ifname);

/* Send the delayed frames due by now_rel_us (maneuver time); 0, or -1 with p->err. */
int plant_flush_due(plant *p, uint64_t now_rel_us);

/* The steering provider (ms_steer_provider.h) of every mode; ctx is the plant. */
int plant_provider(void *ctx, const ms_steer_input *in, uint32_t now_us, ms_steer_output *out);

#endif
