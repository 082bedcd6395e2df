/* ms_e2e.c - CRC-8 SAE J1850 and the Profile 1 style alive-counter checker. */
#include "ms_e2e.h"

/* Bitwise CRC update (poly 0x1D, MSB first).  A 256-byte table would be
 * faster, but eight shifts per byte over 9 bytes per frame is a few hundred
 * cycles on a Cortex-M3 and keeps the code free of a table to verify. */
static uint8_t crc8_update(uint8_t crc, uint8_t byte)
{
    crc = (uint8_t)(crc ^ byte);
    for (unsigned i = 0; i < 8u; i++) {
        bool top = (crc & 0x80u) != 0u;
        crc = (uint8_t)(crc << 1);
        if (top)
            crc = (uint8_t)(crc ^ 0x1Du);
    }
    return crc;
}

uint8_t ms_crc8_j1850(const uint8_t *data, size_t len)
{
    uint8_t crc = 0xFFu;
    for (size_t i = 0; i < len; i++)
        crc = crc8_update(crc, data[i]);
    return (uint8_t)(crc ^ 0xFFu);
}

uint8_t ms_e2e_crc(uint16_t data_id, const uint8_t *data, uint8_t len)
{
    uint8_t crc = 0xFFu;
    crc = crc8_update(crc, (uint8_t)(data_id & 0xFFu));
    crc = crc8_update(crc, (uint8_t)(data_id >> 8));
    for (uint8_t i = 1; i < len; i++)
        crc = crc8_update(crc, data[i]);
    return (uint8_t)(crc ^ 0xFFu);
}

void ms_e2e_protect(uint16_t data_id, uint8_t *data, uint8_t len, uint8_t counter)
{
    data[1] = (uint8_t)((data[1] & 0xF0u) | (counter & 0x0Fu));
    data[0] = ms_e2e_crc(data_id, data, len);
}

bool ms_e2e_rx_init(ms_e2e_rx *rx, const ms_e2e_rx_cfg *cfg)
{
    if (!rx || !cfg || cfg->len < MS_E2E_MIN_LEN || cfg->len > 8u || cfg->max_delta < 1u ||
        cfg->max_delta >= MS_E2E_COUNTER_MOD || cfg->timeout_us == 0u)
        return false;
    *rx = (ms_e2e_rx){0};
    rx->cfg_ = *cfg;
    rx->stale_ = true;
    return true;
}

bool ms_e2e_rx_stale(ms_e2e_rx *rx, uint32_t now_us)
{
    bool stale = !rx->ever_ok_ || (uint32_t)(now_us - rx->last_ok_us_) > rx->cfg_.timeout_us;
    if (stale && !rx->stale_) {
        rx->cnt.stale_events++;
        /* The sender may have restarted while we heard nothing: adopt its
         * counter again instead of rejecting its first frames. */
        rx->synced_ = false;
    }
    rx->stale_ = stale;
    return stale;
}

static ms_e2e_result accept(ms_e2e_rx *rx, ms_e2e_result r, uint8_t counter, uint32_t now_us)
{
    rx->synced_ = true;
    rx->ever_ok_ = true;
    rx->stale_ = false;
    rx->last_counter_ = counter;
    rx->last_ok_us_ = now_us;
    rx->cnt.ok++;
    return r;
}

ms_e2e_result ms_e2e_rx_check(ms_e2e_rx *rx, const uint8_t *data, uint8_t len, uint32_t now_us)
{
    if (len != rx->cfg_.len) {
        rx->cnt.wrong_length++;
        return MS_E2E_WRONG_LENGTH;
    }
    if (ms_e2e_crc(rx->cfg_.data_id, data, len) != data[0]) {
        rx->cnt.wrong_crc++;
        return MS_E2E_WRONG_CRC;
    }
    (void)ms_e2e_rx_stale(rx, now_us);  /* a timeout forces a resync */
    uint8_t counter = ms_e2e_counter_of(data);
    if (!rx->synced_) {
        rx->cnt.initial++;
        return accept(rx, MS_E2E_INITIAL, counter, now_us);
    }
    uint8_t delta = (uint8_t)((counter - rx->last_counter_) & 0x0Fu);
    if (delta == 0u) {
        rx->cnt.repeated++;
        return MS_E2E_REPEATED;
    }
    if (delta == 1u)
        return accept(rx, MS_E2E_OK, counter, now_us);
    if (delta <= rx->cfg_.max_delta) {
        rx->cnt.lost_events++;
        rx->cnt.lost_frames += (uint32_t)(delta - 1u);
        return accept(rx, MS_E2E_OK_SOME_LOST, counter, now_us);
    }
    /* Too large a jump: the data may be arbitrarily old or from a restarted
     * sender.  Discard it but take its counter, so a sender that goes on
     * counting from there is accepted again with its next frame. */
    rx->cnt.wrong_sequence++;
    rx->last_counter_ = counter;
    return MS_E2E_WRONG_SEQUENCE;
}

const char *ms_e2e_result_name(ms_e2e_result r)
{
    switch (r) {
    case MS_E2E_OK: return "ok";
    case MS_E2E_INITIAL: return "initial";
    case MS_E2E_OK_SOME_LOST: return "ok_some_lost";
    case MS_E2E_WRONG_CRC: return "wrong_crc";
    case MS_E2E_REPEATED: return "repeated";
    case MS_E2E_WRONG_SEQUENCE: return "wrong_sequence";
    case MS_E2E_WRONG_LENGTH: return "wrong_length";
    }
    return "unknown";
}
