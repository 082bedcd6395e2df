/* test_e2e.c - CRC-8 SAE J1850 vectors and the alive-counter checker. */
#include <stdint.h>

#include "ms_e2e.h"
#include "ms_test.h"

static void test_crc8_check_value(void)
{
    const uint8_t s[] = { '1', '2', '3', '4', '5', '6', '7', '8', '9' };
    MS_CHECK_EQ_INT(ms_crc8_j1850(s, sizeof s), 0x4B);  /* catalogue check value of CRC-8/SAE-J1850 */
}

/* The example table of the AUTOSAR CRC library specification for Crc_CalculateCRC8. */
static void test_crc8_autosar_examples(void)
{
    static const struct { uint8_t d[9]; uint8_t n; uint8_t crc; } v[] = {
        { { 0x00, 0x00, 0x00, 0x00 }, 4, 0x59 },
        { { 0xF2, 0x01, 0x83 }, 3, 0x37 },
        { { 0x0F, 0xAA, 0x00, 0x55 }, 4, 0x79 },
        { { 0x00, 0xFF, 0x55, 0x11 }, 4, 0xB8 },
        { { 0x33, 0x22, 0x55, 0xAA, 0xBB, 0xCC, 0xDD, 0xEE, 0xFF }, 9, 0xCB },
        { { 0x92, 0x6B, 0x55 }, 3, 0x8C },
        { { 0xFF, 0xFF, 0xFF, 0xFF }, 4, 0x74 },
    };
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++)
        MS_CHECK_MSG(ms_crc8_j1850(v[i].d, v[i].n) == v[i].crc, "vector %zu: got 0x%02X want 0x%02X", i,
                     ms_crc8_j1850(v[i].d, v[i].n), v[i].crc);
}

static void test_e2e_crc_covers_data_id_then_payload(void)
{
    uint8_t f[8] = { 0, 0x35, 1, 2, 3, 4, 5, 6 };
    uint8_t buf[9] = { 0x01, 0x0A, 0x35, 1, 2, 3, 4, 5, 6 };
    MS_CHECK_EQ_INT(ms_e2e_crc(0x0A01u, f, 8), ms_crc8_j1850(buf, 9));
    MS_CHECK(ms_e2e_crc(0x0A01u, f, 8) != ms_e2e_crc(0x0A02u, f, 8));
    f[0] = 0x77;  /* byte 0 (the CRC itself) is not covered */
    MS_CHECK_EQ_INT(ms_e2e_crc(0x0A01u, f, 8), ms_crc8_j1850(buf, 9));
}

static const ms_e2e_rx_cfg cfg = { 0x0A01u, 8, 2, 100000u };

static void frame(uint8_t *f, uint8_t counter, uint8_t fill)
{
    for (int i = 0; i < 8; i++)
        f[i] = (uint8_t)(fill + i);
    f[1] = (uint8_t)(0x30u);
    ms_e2e_protect(cfg.data_id, f, 8, counter);
}

static void test_protect_keeps_upper_nibble(void)
{
    uint8_t f[8];
    frame(f, 0x1Bu, 0);
    MS_CHECK_EQ_INT(f[1], 0x3B);
    MS_CHECK_EQ_INT(ms_e2e_counter_of(f), 0xB);
}

static void test_counter_sequence_and_wrap(void)
{
    ms_e2e_rx rx;
    MS_CHECK(ms_e2e_rx_init(&rx, &cfg));
    uint8_t f[8];
    uint32_t t = 0xFFFFF000u;  /* crosses the 32-bit wrap of the clock on the way */
    for (unsigned i = 0; i < 40; i++, t += 10000u) {
        frame(f, (uint8_t)(i + 7u), (uint8_t)i);
        ms_e2e_result r = ms_e2e_rx_check(&rx, f, 8, t);
        MS_CHECK_EQ_INT(r, i == 0 ? MS_E2E_INITIAL : MS_E2E_OK);
        MS_CHECK(!ms_e2e_rx_stale(&rx, t + 5000u));
    }
    MS_CHECK_EQ_INT(rx.cnt.ok, 40);
    MS_CHECK_EQ_INT(rx.cnt.initial, 1);
}

static void test_repeated_lost_wrong_sequence(void)
{
    ms_e2e_rx rx;
    MS_CHECK(ms_e2e_rx_init(&rx, &cfg));
    uint8_t f[8];
    frame(f, 14, 0);
    MS_CHECK_EQ_INT(ms_e2e_rx_check(&rx, f, 8, 0), MS_E2E_INITIAL);
    MS_CHECK_EQ_INT(ms_e2e_rx_check(&rx, f, 8, 10), MS_E2E_REPEATED);
    frame(f, 0, 1);  /* 14 -> 0: delta 2 across the wrap, one frame lost */
    MS_CHECK_EQ_INT(ms_e2e_rx_check(&rx, f, 8, 20), MS_E2E_OK_SOME_LOST);
    MS_CHECK_EQ_INT(rx.cnt.lost_frames, 1);
    frame(f, 3, 2);  /* delta 3 > max_delta 2 */
    MS_CHECK_EQ_INT(ms_e2e_rx_check(&rx, f, 8, 30), MS_E2E_WRONG_SEQUENCE);
    frame(f, 4, 3);  /* the sender goes on from 3: accepted again */
    MS_CHECK_EQ_INT(ms_e2e_rx_check(&rx, f, 8, 40), MS_E2E_OK);
    MS_CHECK_EQ_INT(rx.cnt.repeated, 1);
    MS_CHECK_EQ_INT(rx.cnt.wrong_sequence, 1);
    MS_CHECK_EQ_INT(rx.cnt.lost_events, 1);
    MS_CHECK_EQ_INT(rx.cnt.ok, 3);
}

static void test_every_single_bit_error_detected(void)
{
    ms_e2e_rx rx;
    uint8_t f[8], g[8];
    frame(f, 5, 0x40);
    for (unsigned bit = 0; bit < 64; bit++) {
        MS_CHECK(ms_e2e_rx_init(&rx, &cfg));
        memcpy(g, f, 8);
        g[bit / 8] = (uint8_t)(g[bit / 8] ^ (1u << (bit % 8)));
        MS_CHECK_MSG(ms_e2e_rx_check(&rx, g, 8, 0) == MS_E2E_WRONG_CRC, "bit %u flip not detected", bit);
    }
    MS_CHECK(ms_e2e_rx_init(&rx, &cfg));
    MS_CHECK_EQ_INT(ms_e2e_rx_check(&rx, f, 8, 0), MS_E2E_INITIAL);
}

static void test_wrong_data_id_and_length(void)
{
    ms_e2e_rx rx;
    MS_CHECK(ms_e2e_rx_init(&rx, &cfg));
    uint8_t f[8] = { 0, 0, 1, 2, 3, 4, 5, 6 };
    ms_e2e_protect(0x0A02u, f, 8, 1);  /* built for the speed message */
    MS_CHECK_EQ_INT(ms_e2e_rx_check(&rx, f, 8, 0), MS_E2E_WRONG_CRC);
    ms_e2e_protect(cfg.data_id, f, 7, 1);
    MS_CHECK_EQ_INT(ms_e2e_rx_check(&rx, f, 7, 0), MS_E2E_WRONG_LENGTH);
    MS_CHECK_EQ_INT(rx.cnt.wrong_crc, 1);
    MS_CHECK_EQ_INT(rx.cnt.wrong_length, 1);
    MS_CHECK_EQ_INT(rx.cnt.ok, 0);
}

static void test_timeout_stale_and_resync(void)
{
    ms_e2e_rx rx;
    MS_CHECK(ms_e2e_rx_init(&rx, &cfg));
    MS_CHECK(ms_e2e_rx_stale(&rx, 0));  /* nothing received yet */
    uint8_t f[8];
    frame(f, 2, 0);
    MS_CHECK_EQ_INT(ms_e2e_rx_check(&rx, f, 8, 1000), MS_E2E_INITIAL);
    MS_CHECK(!ms_e2e_rx_stale(&rx, 1000 + cfg.timeout_us));      /* exactly the timeout: fresh */
    MS_CHECK(ms_e2e_rx_stale(&rx, 1000 + cfg.timeout_us + 1u));  /* beyond it: stale */
    MS_CHECK(ms_e2e_rx_stale(&rx, 1000 + cfg.timeout_us + 2u));
    MS_CHECK_EQ_INT(rx.cnt.stale_events, 1);
    frame(f, 9, 1);  /* a restarted sender: any counter is adopted after the timeout */
    MS_CHECK_EQ_INT(ms_e2e_rx_check(&rx, f, 8, 300000), MS_E2E_INITIAL);
    MS_CHECK(!ms_e2e_rx_stale(&rx, 300001));
    /* A timeout noticed only when the next frame arrives also resyncs. */
    frame(f, 1, 2);
    MS_CHECK_EQ_INT(ms_e2e_rx_check(&rx, f, 8, 500000), MS_E2E_INITIAL);
    MS_CHECK_EQ_INT(rx.cnt.stale_events, 2);
}

static void test_init_rejects_bad_cfg(void)
{
    ms_e2e_rx rx;
    ms_e2e_rx_cfg c = cfg;
    c.len = 1;
    MS_CHECK(!ms_e2e_rx_init(&rx, &c));
    c = cfg;
    c.max_delta = 0;
    MS_CHECK(!ms_e2e_rx_init(&rx, &c));
    c.max_delta = 16;
    MS_CHECK(!ms_e2e_rx_init(&rx, &c));
    c = cfg;
    c.timeout_us = 0;
    MS_CHECK(!ms_e2e_rx_init(&rx, &c));
    MS_CHECK(!ms_e2e_rx_init(NULL, &cfg));
    MS_CHECK(strcmp(ms_e2e_result_name(MS_E2E_WRONG_CRC), "wrong_crc") == 0);
}

int main(void)
{
    MS_RUN(test_crc8_check_value);
    MS_RUN(test_crc8_autosar_examples);
    MS_RUN(test_e2e_crc_covers_data_id_then_payload);
    MS_RUN(test_protect_keeps_upper_nibble);
    MS_RUN(test_counter_sequence_and_wrap);
    MS_RUN(test_repeated_lost_wrong_sequence);
    MS_RUN(test_every_single_bit_error_detected);
    MS_RUN(test_wrong_data_id_and_length);
    MS_RUN(test_timeout_stale_and_resync);
    MS_RUN(test_init_rejects_bad_cfg);
    return ms_test_finish();
}
