/* busmon_check.h - the independent bus monitor's checks (test code, not product).
 *
 * Fed every frame seen on the bus with its receive time, it decodes each one
 * with the protocol table (ms_proto), recomputes the E2E CRC of steerd's own
 * frames, and checks every wheel command against its wheel's mechanical limit
 * and slew rate.  The slew check is per command frame (one frame per axle per
 * core step), |delta| <= slew * step + 1 bus LSB, so it holds in the
 * lockstep mode too, where bus time says nothing about core time; the first
 * frame is checked against the reset state (all wheels 0).
 * It also follows the node state in the status frames: each entry into the
 * safe state is reported with the number of status frames (node cycles) since
 * the last demand frame with a valid CRC.
 */
#ifndef BUSMON_CHECK_H
#define BUSMON_CHECK_H

#include <stdbool.h>
#include <stdint.h>

#include "ms_can_frame.h"
#include "ms_config.h"

typedef struct {
    uint32_t frames, unknown_id;
    uint32_t demand, demand_bad_crc, demand_bad_decode;
    uint32_t speed, speed_bad_crc, speed_bad_decode;
    uint32_t wheel, wheel_bad_decode, wheel_bad_crc, wheel_bad_counter, wheel_bad_axle;
    uint32_t limit_violations, slew_violations;
    uint32_t status, status_bad_decode, status_bad_crc;
    uint32_t heartbeat, heartbeat_bad_decode;
    uint32_t safe_entries, safe_exits;
    uint32_t cycles_to_safe_max;      /* max over safe entries (after a first valid demand) of
                                         status frames since the last valid demand */
    uint32_t cycles_to_safe_last;
    double max_limit_ratio;           /* max |angle| / mech limit over all wheel frames */
    double max_slew_ratio;            /* max |delta| / (slew * step) */
    uint32_t fault_bits_seen;         /* OR of every status frame's fault bits */
} busmon_stats;

typedef struct {
    ms_steer_cfg cfg;
    uint32_t step_us;
    bool seen[MS_MAX_AXLES];
    int32_t last_angle[MS_MAX_AXLES][MS_WHEELS_PER_AXLE];  /* Q29 */
    uint8_t last_counter[MS_MAX_AXLES];
    bool status_seen;
    uint8_t last_state;
    uint32_t status_since_demand;
    bool demand_seen;                 /* a demand with a valid CRC was seen */
    busmon_stats st;
    char first_violation[256];
} busmon;

/* Start monitoring a node with this configuration and core step. */
void busmon_init(busmon *m, const ms_steer_cfg *cfg, uint32_t step_us);

/* Check one frame seen on the bus. */
void busmon_frame(busmon *m, const ms_can_frame *f);

/* Print every counter as key=value lines (prefix "busmon_"). */
void busmon_print(const busmon *m);

#endif
