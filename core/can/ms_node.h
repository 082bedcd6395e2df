/* ms_node.h - the steering node's logic, shared by build/steerd and the ECU image.
 *
 * HAL-agnostic (libcanard style): the caller owns the state, passes received
 * frames in with ms_node_rx() and the time as an argument, and sends the
 * frames ms_node_step() produces.  Per received frame: identify it, run the
 * E2E check (length, CRC, alive counter), decode with range checks, and keep
 * the payload only when everything passed.  Per step: decide once per stream
 * whether its last used value is fresh (ms_steer_fresh on its receive time and
 * the core's timeout) and hand that to the core (ms_steer_step_fresh), to the
 * status frame's stale bits and to the counters; run exactly one core step,
 * and produce one wheel-command frame per configured axle, one status frame
 * and, when due, the heartbeat.  NodeState is Init from
 * ms_node_init until the first step with valid inputs, then Active, or Safe
 * while the core is in its safe state; it never returns to Init.
 *
 * Integer only, no I/O, no allocation: compiles with -mgeneral-regs-only -ffreestanding.
 */
#ifndef MS_NODE_H
#define MS_NODE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "ms_can_frame.h"
#include "ms_e2e.h"
#include "ms_proto.h"
#include "ms_steer.h"

#define MS_NODE_MAX_TX (MS_MAX_AXLES + 2)  /* wheel frames + status + heartbeat */

typedef struct {
    uint8_t max_delta;              /* E2E: largest accepted alive-counter step, 1..15 */
    uint32_t heartbeat_period_us;   /* > 0 */
} ms_node_cfg;

/* max_delta 2 (one lost frame tolerated), heartbeat every 100 ms. */
extern const ms_node_cfg ms_node_cfg_default;

/* Node counters; all wrap at 2^32. */
typedef struct {
    uint32_t rx_frames;             /* frames given to ms_node_rx */
    uint32_t rx_ignored;            /* not a message this node receives (or ext/RTR/error) */
    uint32_t demand_used;           /* demand frames that passed every check */
    uint32_t speed_used;
    uint32_t demand_invalid;        /* passed E2E but out of range (bus range or the vehicle's): discarded */
    uint32_t speed_invalid;         /* passed E2E, out of range: the node is Safe until a speed in range */
    uint32_t demand_stale_events;   /* fresh -> stale transitions seen at a step */
    uint32_t speed_stale_events;
    uint32_t steps;
    uint32_t safe_steps;            /* steps whose output had MS_ST_SAFE */
    uint32_t tx_frames;             /* frames produced by ms_node_step */
    uint32_t encode_errors;         /* a command outside the protocol's range (not sent) */
    uint32_t tx_failures;           /* reported by the caller */
    uint32_t overruns;              /* reported by the caller */
    uint32_t bus_errors;            /* reported by the caller */
    uint32_t ecu_faults;            /* reported by the caller */
} ms_node_counters;

/* Caller-owned state.  Private: the fields (names ending in '_') are read and
 * written by ms_node.c only (tests/lint/private.sh checks every other file);
 * use the accessors below. */
typedef struct {
    ms_steer core_;
    ms_node_cfg cfg_;
    ms_e2e_rx demand_rx_;
    ms_e2e_rx speed_rx_;
    ms_msg_demand demand_;          /* last used demand */
    ms_msg_speed speed_;            /* last used speed */
    bool have_demand_, have_speed_;
    bool demand_expired_, speed_expired_; /* found stale at a step since the last used frame */
    bool demand_stale_, speed_stale_; /* at the last step */
    uint32_t demand_time_us_, speed_time_us_;
    uint8_t demand_counter_;        /* alive counter of the last used demand */
    uint8_t tx_counter_[MS_MSG_COUNT];
    bool hb_sent_;
    uint8_t hb_counter_;
    uint32_t next_hb_us_;           /* heartbeat grid: first send + k * heartbeat_period_us */
    uint16_t faults_latched_;       /* MS_FLT_* events since the last status frame */
    ms_node_state state_;
    ms_steer_output out_;           /* output of the last step */
    ms_node_counters cnt_;
} ms_node;

typedef enum {
    MS_NODE_OK = 0,
    MS_NODE_E_CONFIG,               /* ms_steer_init rejected the vehicle configuration */
    MS_NODE_E_PARAMS,               /* ms_steer_init rejected the params */
    MS_NODE_E_NODE_CFG              /* max_delta or heartbeat period out of range */
} ms_node_init_result;

/* What ms_node_rx did with a frame. */
typedef enum {
    MS_NODE_RX_IGNORED = 0,         /* not for this node */
    MS_NODE_RX_DEMAND,              /* a demand-ID frame (used or not): triggers a step in rx mode */
    MS_NODE_RX_SPEED                /* a speed-ID frame (used or not) */
} ms_node_rx_kind;

typedef struct {
    ms_node_rx_kind kind;
    ms_e2e_result e2e;              /* valid for DEMAND / SPEED */
    ms_proto_status proto;          /* decode result when E2E accepted, else MS_PROTO_OK; E_RANGE
                                     * also for a demand beyond ms_steer_demand_in_range */
    bool used;                      /* the payload replaced the previous value (an out-of-range
                                     * speed is not used, but puts the node in its safe state) */
} ms_node_rx_result;

/* Initialise: core reset, receivers unsynchronised, timeouts from par. */
ms_node_init_result ms_node_init(ms_node *n, const ms_steer_cfg *cfg, const ms_steer_params *par,
                                 const ms_node_cfg *ncfg);

/* Process one received frame; now_us is its receive time. */
ms_node_rx_result ms_node_rx(ms_node *n, const ms_can_frame *f, uint32_t now_us);

/* Run one core step at now_us and write the frames to send into out[]; returns
 * their number (<= MS_NODE_MAX_TX): wheel frames of axles 0..n_axles-1, the
 * status frame, then the heartbeat when due.  Heartbeats keep to a grid of
 * heartbeat_period_us from the first one (sent with the first step at most
 * step_us/2 before their due time), so wake-up jitter does not accumulate. */
size_t ms_node_step(ms_node *n, uint32_t now_us, ms_can_frame out[MS_NODE_MAX_TX]);

/* Report events of the caller's loop; they appear in the next status frame. */
void ms_node_note_overrun(ms_node *n);
void ms_node_note_tx_failure(ms_node *n);
void ms_node_note_bus_error(ms_node *n);
/* The platform runs degraded or has restarted after a fault (MS_FLT_ECU). */
void ms_node_note_ecu_fault(ms_node *n);

/* One named counter of a received signal (demand or speed). */
typedef struct {
    const char *name;               /* "ok", "initial", ...: steerd prints <signal>_<name>= */
    uint32_t value;
} ms_node_counter;

#define MS_NODE_N_SIGNAL_COUNTERS 10u

/* The per-signal counters in their reporting order: ok (frames used: passed
 * E2E and range), initial, wrong_crc, repeated, lost_events, lost_frames,
 * wrong_sequence, wrong_length, out_of_range (passed E2E, failed the range),
 * stale_events.  ok + out_of_range = every frame E2E accepted. */
void ms_node_signal_counters(const ms_node *n, bool speed, ms_node_counter out[MS_NODE_N_SIGNAL_COUNTERS]);

/* Output of the last step (all zero before the first). */
static inline const ms_steer_output *ms_node_output(const ms_node *n) { return &n->out_; }

/* Counters. */
static inline const ms_node_counters *ms_node_counts(const ms_node *n) { return &n->cnt_; }

/* The E2E receivers' counters of the demand and the speed stream. */
static inline const ms_e2e_counters *ms_node_demand_e2e(const ms_node *n) { return &n->demand_rx_.cnt; }
static inline const ms_e2e_counters *ms_node_speed_e2e(const ms_node *n) { return &n->speed_rx_.cnt; }

/* The steering core's parameters (step length, timeouts) the node runs with. */
static inline const ms_steer_params *ms_node_params(const ms_node *n) { return ms_steer_params_of(&n->core_); }

/* The last used demand (seq tells which step of the sender it was). */
static inline const ms_msg_demand *ms_node_demand(const ms_node *n) { return &n->demand_; }

/* The speed the core is given (an out-of-range one replaced by "invalid"). */
static inline const ms_msg_speed *ms_node_speed(const ms_node *n) { return &n->speed_; }

#endif
