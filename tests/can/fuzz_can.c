/* fuzz_can.c - libFuzzer target: frame decoders, the E2E checker and the node.
 *
 * Input: a sequence of 12-byte records
 *   [sel][len][data 0..7][dt lo][dt hi]
 * sel bits 0-3 pick the identifier (the protocol's and two foreign ones),
 * bit 4 EXTENDED, bit 5 RTR, bit 6 ERROR, bit 7 "run a node step after it";
 * dt advances the clock in 100 us units.  Every property below aborts when
 * violated, so a crash report means a real bug (or UB, under UBSan).
 * Built by tests/can/fuzz.sh with clang -fsanitize=fuzzer,address,undefined;
 * build/tests/can/fuzz_replay runs the committed corpus through it as a test.
 */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include "ms_e2e.h"
#include "ms_node.h"
#include "ms_proto.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define REQUIRE(c) do { if (!(c)) abort(); } while (0)

static const uint32_t ids[16] = { 0x100, 0x101, 0x200, 0x201, 0x202, 0x203, 0x204, 0x205,
                                  0x300, 0x701, 0x123, 0x7FF, 0x100, 0x101, 0x100, 0x101 };

static void check_decoders(const ms_can_frame *f)
{
    ms_msg_demand d, d2;
    ms_can_frame g;
    if (ms_proto_decode_demand(f, &d) == MS_PROTO_OK) {
        REQUIRE(d.demand >= -843314856 && d.demand <= 843314856);
        REQUIRE(d.kind == MS_DEMAND_ANGLE || (d.demand >= -MS_Q29_ONE && d.demand <= MS_Q29_ONE));
        REQUIRE(ms_proto_encode_demand(&d, ms_e2e_counter_of(f->data), &g) == MS_PROTO_OK);
        REQUIRE(ms_proto_decode_demand(&g, &d2) == MS_PROTO_OK);
        REQUIRE(d2.demand == d.demand && d2.kind == d.kind && d2.mapping == d.mapping && d2.seq == d.seq);
        REQUIRE(g.data[0] == ms_e2e_crc(ms_proto_msgs[MS_MSG_DEMAND].data_id, g.data, g.len));
    }
    ms_msg_speed s, s2;
    if (ms_proto_decode_speed(f, &s) == MS_PROTO_OK) {
        REQUIRE(s.speed_mps >= -100 * 65536 && s.speed_mps <= 100 * 65536);
        REQUIRE(ms_proto_encode_speed(&s, 0, &g) == MS_PROTO_OK);
        REQUIRE(ms_proto_decode_speed(&g, &s2) == MS_PROTO_OK);
        REQUIRE(s2.speed_mps == s.speed_mps && s2.valid == s.valid && s2.seq == s.seq);
    }
    uint8_t axle, axle2;
    ms_msg_wheel w, w2;
    if (ms_proto_decode_wheel(f, &axle, &w) == MS_PROTO_OK) {
        REQUIRE(axle < MS_MAX_AXLES);
        for (int i = 0; i < 2; i++) {
            REQUIRE(w.angle_rad[i] >= -843314856 && w.angle_rad[i] <= 843314856);
            REQUIRE(w.angle_rad[i] % 128 == 0);
            REQUIRE(ms_proto_wheel_angle_on_bus(w.angle_rad[i]) == w.angle_rad[i]);
        }
        REQUIRE(ms_proto_encode_wheel(axle, &w, 1, &g) == MS_PROTO_OK);
        REQUIRE(ms_proto_decode_wheel(&g, &axle2, &w2) == MS_PROTO_OK);
        REQUIRE(axle2 == axle && w2.angle_rad[0] == w.angle_rad[0] && w2.angle_rad[1] == w.angle_rad[1]);
    }
    ms_msg_status st, st2;
    if (ms_proto_decode_status(f, &st) == MS_PROTO_OK) {
        REQUIRE(st.state <= MS_NODE_SAFE && st.core_status <= 0xFFF && st.faults <= 0xFFF);
        REQUIRE(ms_proto_encode_status(&st, 2, &g) == MS_PROTO_OK);
        REQUIRE(ms_proto_decode_status(&g, &st2) == MS_PROTO_OK);
        REQUIRE(st2.faults == st.faults && st2.demand_seq == st.demand_seq && st2.overruns == st.overruns);
    }
    ms_msg_heartbeat h;
    if (ms_proto_decode_heartbeat(f, &h) == MS_PROTO_OK)
        REQUIRE(h.state <= MS_NODE_SAFE);
    /* The generic signal reader never reads outside the 8 data bytes. */
    ms_msg_index mi;
    if (ms_proto_find(f->id, &mi)) {
        const ms_msg_def *m = &ms_proto_msgs[mi];
        for (unsigned i = 0; i < m->n_signals; i++) {
            int64_t v;
            if (ms_proto_get(&m->signals[i], f->data, &v) == MS_PROTO_OK)
                REQUIRE(v >= m->signals[i].min_value && v <= m->signals[i].max_value);
        }
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static ms_node node;  /* large: static, re-initialised for every input */
    if (ms_node_init(&node, &ms_cfg_original, &ms_steer_params_default, &ms_node_cfg_default) != MS_NODE_OK)
        abort();
    ms_e2e_rx rx;
    ms_e2e_rx_cfg cfg = { ms_proto_msgs[MS_MSG_DEMAND].data_id, 8, 3, 50000 };
    REQUIRE(ms_e2e_rx_init(&rx, &cfg));
    uint32_t t = 0xFFFF0000u + (size ? data[0] : 0u) * 977u;  /* exercise the clock wrap */
    uint32_t checks = 0;
    for (size_t off = 0; off + 12 <= size; off += 12) {
        const uint8_t *r = data + off;
        ms_can_frame f = { ids[r[0] & 0x0Fu], r[1], 0, { 0 }, 0 };
        f.flags = (uint8_t)(((r[0] & 0x10u) ? MS_CAN_FLAG_EXTENDED : 0u) | ((r[0] & 0x20u) ? MS_CAN_FLAG_RTR : 0u) |
                            ((r[0] & 0x40u) ? MS_CAN_FLAG_ERROR : 0u));
        for (int i = 0; i < 8; i++)
            f.data[i] = r[2 + i];
        t += (uint32_t)(r[10] | (r[11] << 8)) * 100u;
        f.timestamp_us = t;
        check_decoders(&f);

        if (f.len <= 8) {
            ms_e2e_result e = ms_e2e_rx_check(&rx, f.data, f.len, t);
            checks++;
            if (ms_e2e_accepted(e))
                REQUIRE(f.len == 8 && f.data[0] == ms_e2e_crc(cfg.data_id, f.data, 8));
            const ms_e2e_counters *c = &rx.cnt;
            REQUIRE(c->ok + c->wrong_crc + c->repeated + c->wrong_sequence + c->wrong_length == checks);
            (void)ms_e2e_rx_stale(&rx, t);
            ms_node_rx_result nr = ms_node_rx(&node, &f, t);
            if (nr.used)
                REQUIRE(ms_e2e_accepted(nr.e2e) && nr.proto == MS_PROTO_OK);
            /* Every E2E-accepted frame is either used or counted out of range. */
            const ms_node_counters *nc = ms_node_counts(&node);
            REQUIRE(nc->demand_used + nc->demand_invalid == ms_node_demand_e2e(&node)->ok);
            REQUIRE(nc->speed_used + nc->speed_invalid == ms_node_speed_e2e(&node)->ok);
        }
        if (r[0] & 0x80u) {
            ms_can_frame out[MS_NODE_MAX_TX];
            size_t k = ms_node_step(&node, t, out);
            REQUIRE(k == 5u || k == 6u);  /* 4 axles + status (+ heartbeat) */
            REQUIRE(ms_node_counts(&node)->encode_errors == 0);
            const ms_steer_output *o = ms_node_output(&node);
            for (unsigned a = 0; a < ms_cfg_original.n_axles; a++)
                for (unsigned sd = 0; sd < 2; sd++) {
                    int32_t lim = ms_cfg_original.axle[a].wheel[sd].mech_limit_rad;
                    REQUIRE(o->angle_rad[a][sd] >= -lim && o->angle_rad[a][sd] <= lim);
                }
            for (size_t i = 0; i < k; i++) {
                ms_msg_index mi;
                REQUIRE(ms_proto_find(out[i].id, &mi));
                if (ms_proto_msgs[mi].data_id)
                    REQUIRE(out[i].data[0] == ms_e2e_crc(ms_proto_msgs[mi].data_id, out[i].data, out[i].len));
                check_decoders(&out[i]);
            }
        }
    }
    return 0;
}
