/* ms_e2e.h - end-to-end protection of CAN frames, AUTOSAR E2E Profile 1 style.
 *
 * Layout of every protected frame (see docs/can.md and data/multisteer.dbc):
 *   byte 0           CRC-8 SAE J1850 (poly 0x1D, init 0xFF, xor-out 0xFF)
 *                    over the 16-bit data ID (low byte, then high byte)
 *                    followed by payload bytes 1..len-1;
 *   byte 1 bits 0-3  4-bit alive counter, +1 (mod 16) per transmitted frame.
 * The data ID is never transmitted: a frame that arrives under the wrong CAN
 * identifier, or was built for another message, fails the CRC.
 *
 * The receiver keeps an ms_e2e_rx per message (caller-owned, time passed in)
 * and classifies every frame; only OK, INITIAL and OK_SOME_LOST frames may be
 * used.  Integer only, no I/O: compiles with -mgeneral-regs-only -ffreestanding.
 */
#ifndef MS_E2E_H
#define MS_E2E_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define MS_E2E_COUNTER_MOD 16u   /* the alive counter counts 0..15 */
#define MS_E2E_MIN_LEN 2u        /* CRC byte + counter byte */

/* Classification of one received frame. */
typedef enum {
    MS_E2E_OK = 0,           /* counter advanced by exactly 1: use it */
    MS_E2E_INITIAL,          /* first frame after init or after a timeout: use it, counter adopted */
    MS_E2E_OK_SOME_LOST,     /* counter advanced by 2..max_delta: use it, frames were lost */
    MS_E2E_WRONG_CRC,        /* CRC mismatch (corrupted, or wrong data ID): discard */
    MS_E2E_REPEATED,         /* same counter as the last accepted frame: discard */
    MS_E2E_WRONG_SEQUENCE,   /* counter jumped by more than max_delta: discard, resync on it */
    MS_E2E_WRONG_LENGTH      /* DLC differs from the message's length: discard */
} ms_e2e_result;

/* Receiver configuration of one message. */
typedef struct {
    uint16_t data_id;        /* per-message data ID folded into the CRC */
    uint8_t len;             /* expected DLC, MS_E2E_MIN_LEN..8 */
    uint8_t max_delta;       /* largest accepted counter step, 1..15 (1: no loss tolerated) */
    uint32_t timeout_us;     /* no accepted frame for longer than this: stale */
} ms_e2e_rx_cfg;

/* Event counters of one receiver; all wrap at 2^32. */
typedef struct {
    uint32_t ok;             /* frames accepted (OK + INITIAL + OK_SOME_LOST) */
    uint32_t initial;        /* of which (re)synchronisations */
    uint32_t lost_events;    /* accepted frames that showed a gap (OK_SOME_LOST) */
    uint32_t lost_frames;    /* frames missing in those gaps */
    uint32_t wrong_crc;
    uint32_t repeated;
    uint32_t wrong_sequence;
    uint32_t wrong_length;
    uint32_t stale_events;   /* transitions from fresh to stale */
} ms_e2e_counters;

/* Caller-owned receiver state.  Private: the fields whose names end in '_' are
 * read and written by ms_e2e.c only (tests/lint/private.sh checks it); cnt is
 * public and read-only for the caller. */
typedef struct {
    ms_e2e_rx_cfg cfg_;
    bool synced_;            /* a counter value has been adopted */
    bool ever_ok_;           /* some frame was accepted since init */
    bool stale_;             /* the stale state at the last check */
    uint8_t last_counter_;
    uint32_t last_ok_us_;    /* time of the last accepted frame */
    ms_e2e_counters cnt;
} ms_e2e_rx;

/* Standard CRC-8 SAE J1850 (init 0xFF, xor-out 0xFF) of len bytes; "123456789" gives 0x4B. */
uint8_t ms_crc8_j1850(const uint8_t *data, size_t len);

/* The E2E CRC of a frame: over data_id (low, high) then data[1..len-1]; len >= 1. */
uint8_t ms_e2e_crc(uint16_t data_id, const uint8_t *data, uint8_t len);

/* Write counter (mod 16) into byte 1 bits 0-3 (keeping bits 4-7) and the CRC into byte 0; len >= 2. */
void ms_e2e_protect(uint16_t data_id, uint8_t *data, uint8_t len, uint8_t counter);

/* The alive counter of a frame (byte 1 bits 0-3); len >= 2. */
static inline uint8_t ms_e2e_counter_of(const uint8_t *data) { return (uint8_t)(data[1] & 0x0Fu); }

/* Initialise a receiver: not synchronised, stale, counters zero.  Returns false on a bad cfg. */
bool ms_e2e_rx_init(ms_e2e_rx *rx, const ms_e2e_rx_cfg *cfg);

/* Classify one received frame at now_us and update the state and counters. */
ms_e2e_result ms_e2e_rx_check(ms_e2e_rx *rx, const uint8_t *data, uint8_t len, uint32_t now_us);

/* True when r means the payload may be used. */
static inline bool ms_e2e_accepted(ms_e2e_result r)
{
    return r == MS_E2E_OK || r == MS_E2E_INITIAL || r == MS_E2E_OK_SOME_LOST;
}

/* Stale check at now_us: true when nothing was accepted yet or the last accepted
 * frame is older than cfg.timeout_us; counts a stale event on each fresh->stale
 * transition and forces a resynchronisation on the next valid frame. */
bool ms_e2e_rx_stale(ms_e2e_rx *rx, uint32_t now_us);

/* Static name of a result, e.g. "wrong_crc". */
const char *ms_e2e_result_name(ms_e2e_result r);

#endif
