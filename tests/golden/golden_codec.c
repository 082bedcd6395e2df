/* golden_codec.c - see golden_codec.h. */
#include "golden_codec.h"

#include <stdint.h>

#include "ms_e2e.h"
#include "ms_proto.h"

typedef struct {
    char buf[256];
    unsigned n;
    void (*emit)(void *, const char *);
    void *ctx;
} line_t;

static void put_s(line_t *l, const char *s)
{
    while (*s && l->n < sizeof l->buf - 1u)
        l->buf[l->n++] = *s++;
}

static void put_i(line_t *l, int64_t v)
{
    char t[24];
    unsigned k = 0;
    uint64_t u = v < 0 ? (uint64_t)0 - (uint64_t)v : (uint64_t)v;
    do {
        t[k++] = (char)('0' + (int)(u % 10u));
        u /= 10u;
    } while (u && k < sizeof t);
    if (v < 0 && l->n < sizeof l->buf - 1u)
        l->buf[l->n++] = '-';
    while (k && l->n < sizeof l->buf - 1u)
        l->buf[l->n++] = t[--k];
}

static void put_kv(line_t *l, const char *k, int64_t v)
{
    put_s(l, " ");
    put_s(l, k);
    put_s(l, "=");
    put_i(l, v);
}

static void put_hex(line_t *l, uint32_t v, unsigned digits)
{
    static const char hx[] = "0123456789ABCDEF";
    for (unsigned i = digits; i-- > 0;)
        if (l->n < sizeof l->buf - 1u)
            l->buf[l->n++] = hx[(v >> (4u * i)) & 0xFu];
}

static void begin(line_t *l, const char *tag)
{
    l->n = 0;
    put_s(l, tag);
}

static void end(line_t *l)
{
    l->buf[l->n] = '\0';
    l->emit(l->ctx, l->buf);
}

static void put_frame(line_t *l, const ms_can_frame *f)
{
    put_s(l, " frame=");
    put_hex(l, f->id, 3);
    put_s(l, "#");
    for (unsigned i = 0; i < f->len && i < 8u; i++)
        put_hex(l, f->data[i], 2);
}

static void put_st(line_t *l, ms_proto_status st)
{
    put_s(l, " st=");
    put_s(l, ms_proto_status_name(st));
}

static uint32_t lcg(uint32_t *s)
{
    *s = *s * 1664525u + 1013904223u;
    return *s;
}

static void demands(line_t *l)
{
    static const struct { uint8_t kind, map; int32_t v; uint16_t seq; } d[] = {
        { 0, 0, 0, 0 }, { 0, 1, 536870912, 1 }, { 0, 1, -536870912, 2 }, { 1, 1, 251658240, 65535 },
        { 1, 0, -843314856, 4660 }, { 1, 0, 843314856, 7 }, { 0, 0, 536870913, 8 }, { 1, 1, 843314857, 9 },
        { 0, 1, -123456789, 10 },
    };
    for (unsigned i = 0; i < sizeof d / sizeof d[0]; i++) {
        ms_msg_demand m = { (ms_demand_kind)d[i].kind, (ms_mapping)d[i].map, d[i].v, d[i].seq }, g = { 0, 0, 0, 0 };
        ms_can_frame f;
        ms_proto_status st = ms_proto_encode_demand(&m, (uint8_t)(i * 3u), &f);
        begin(l, "demand_enc");
        put_kv(l, "i", i);
        put_kv(l, "kind", d[i].kind);
        put_kv(l, "map", d[i].map);
        put_kv(l, "value", d[i].v);
        put_kv(l, "seq", d[i].seq);
        put_st(l, st);
        if (st == MS_PROTO_OK)
            put_frame(l, &f);
        end(l);
        if (st != MS_PROTO_OK)
            continue;
        st = ms_proto_decode_demand(&f, &g);
        begin(l, "demand_dec");
        put_kv(l, "i", i);
        put_st(l, st);
        put_kv(l, "kind", g.kind);
        put_kv(l, "map", g.mapping);
        put_kv(l, "value", g.demand);
        put_kv(l, "seq", g.seq);
        end(l);
    }
}

static void speeds(line_t *l)
{
    static const int32_t v[] = { 0, 182044, -65536, 1456355, 6553600, -6553600, 6553601 };
    for (unsigned i = 0; i < sizeof v / sizeof v[0]; i++) {
        ms_msg_speed m = { (i % 2u) == 0u, v[i], (uint16_t)(i * 1111u) }, g = { false, 0, 0 };
        ms_can_frame f;
        ms_proto_status st = ms_proto_encode_speed(&m, (uint8_t)(15u - i), &f);
        begin(l, "speed_enc");
        put_kv(l, "i", i);
        put_kv(l, "value", v[i]);
        put_st(l, st);
        if (st == MS_PROTO_OK) {
            put_frame(l, &f);
            st = ms_proto_decode_speed(&f, &g);
            put_s(l, " dec");
            put_st(l, st);
            put_kv(l, "valid", g.valid);
            put_kv(l, "value", g.speed_mps);
            put_kv(l, "seq", g.seq);
        }
        end(l);
    }
}

static void wheels(line_t *l)
{
    uint32_t s = 20260101u;
    for (unsigned i = 0; i < 24; i++) {
        int32_t a = (int32_t)(lcg(&s) % 1686629713u) - 843314856;
        int32_t b = (int32_t)(lcg(&s) % 1686629713u) - 843314856;
        if (i == 0) {
            a = 64;
            b = -64;
        }
        ms_msg_wheel m = { (uint8_t)(i % 16u), { a, b } }, g = { 0, { 0, 0 } };
        ms_can_frame f;
        uint8_t axle = (uint8_t)(i % MS_MAX_AXLES), back = 0;
        ms_proto_status st = ms_proto_encode_wheel(axle, &m, (uint8_t)i, &f);
        begin(l, "wheel");
        put_kv(l, "i", i);
        put_kv(l, "axle", axle);
        put_kv(l, "left", a);
        put_kv(l, "right", b);
        put_st(l, st);
        if (st == MS_PROTO_OK) {
            put_frame(l, &f);
            st = ms_proto_decode_wheel(&f, &back, &g);
            put_s(l, " dec");
            put_st(l, st);
            put_kv(l, "axle", back);
            put_kv(l, "echo", g.demand_counter);
            put_kv(l, "left", g.angle_rad[0]);
            put_kv(l, "right", g.angle_rad[1]);
        }
        end(l);
    }
}

static void status_hb(line_t *l)
{
    ms_msg_status m = { MS_NODE_SAFE, 0x0083, MS_FLT_DEMAND_STALE | MS_FLT_SPEED_CRC, 17, 40000 }, g;
    ms_can_frame f;
    ms_proto_status st = ms_proto_encode_status(&m, 9, &f);
    begin(l, "status");
    put_st(l, st);
    put_frame(l, &f);
    st = ms_proto_decode_status(&f, &g);
    put_s(l, " dec");
    put_st(l, st);
    put_kv(l, "state", g.state);
    put_kv(l, "core", g.core_status);
    put_kv(l, "faults", g.faults);
    put_kv(l, "overruns", g.overruns);
    put_kv(l, "seq", g.demand_seq);
    end(l);
    ms_msg_heartbeat h = { MS_NODE_ACTIVE, 200 }, hg;
    st = ms_proto_encode_heartbeat(&h, &f);
    begin(l, "heartbeat");
    put_st(l, st);
    put_frame(l, &f);
    st = ms_proto_decode_heartbeat(&f, &hg);
    put_s(l, " dec");
    put_st(l, st);
    put_kv(l, "state", hg.state);
    put_kv(l, "counter", hg.counter);
    end(l);
}

static void bad_frames(line_t *l)
{
    ms_msg_demand m = { MS_DEMAND_FRACTION, MS_MAP_LINEAR, 0, 0 }, g;
    ms_can_frame f;
    (void)ms_proto_encode_demand(&m, 0, &f);
    ms_can_frame v[4] = { f, f, f, f };
    v[0].len = 7;
    v[1].flags = MS_CAN_FLAG_EXTENDED;
    v[2].data[5] = 0x40;  /* value 2^30 = 2.0 as a fraction */
    v[3].data[1] = 0x10;  /* same as an angle: 2.0 rad > pi/2 */
    v[3].data[5] = 0x40;
    for (unsigned i = 0; i < 4; i++) {
        begin(l, "demand_bad");
        put_kv(l, "i", i);
        put_st(l, ms_proto_decode_demand(&v[i], &g));
        end(l);
    }
}

static void e2e(line_t *l)
{
    static const uint8_t data[] = { '1', '2', '3', '4', '5', '6', '7', '8', '9' };
    begin(l, "crc8_check");
    put_kv(l, "crc", ms_crc8_j1850(data, sizeof data));
    end(l);
    ms_e2e_rx rx;
    ms_e2e_rx_cfg cfg = { 0x0A01u, 8, 2, 50000u };
    (void)ms_e2e_rx_init(&rx, &cfg);
    /* Script: counter to send, bit to flip (-1: none), time step. */
    static const struct { uint8_t ctr; int8_t flip; uint32_t dt; } s[] = {
        { 3, -1, 0 }, { 4, -1, 10000 }, { 4, -1, 10000 }, { 6, -1, 10000 }, { 7, 12, 10000 }, { 8, -1, 10000 },
        { 12, -1, 10000 }, { 13, -1, 10000 }, { 14, -1, 10000 }, { 15, -1, 10000 }, { 0, -1, 10000 },
        { 1, -1, 60000 }, { 9, -1, 10000 }, { 10, 63, 10000 }, { 10, -1, 10000 },
    };
    uint32_t t = 0xFFFF0000u;
    for (unsigned i = 0; i < sizeof s / sizeof s[0]; i++) {
        uint8_t fr[8] = { 0, 0x20, (uint8_t)i, 0x11, 0x22, 0x33, 0x44, 0x55 };
        ms_e2e_protect(cfg.data_id, fr, 8, s[i].ctr);
        if (s[i].flip >= 0)
            fr[s[i].flip / 8] = (uint8_t)(fr[s[i].flip / 8] ^ (1u << (s[i].flip % 8)));
        t += s[i].dt;
        ms_e2e_result r = ms_e2e_rx_check(&rx, fr, 8, t);
        begin(l, "e2e");
        put_kv(l, "i", i);
        put_kv(l, "ctr", s[i].ctr);
        put_kv(l, "crc", fr[0]);
        put_s(l, " result=");
        put_s(l, ms_e2e_result_name(r));
        put_kv(l, "stale_after", ms_e2e_rx_stale(&rx, t + 20000u));
        put_kv(l, "ok", rx.cnt.ok);
        put_kv(l, "crc_err", rx.cnt.wrong_crc);
        put_kv(l, "rep", rx.cnt.repeated);
        put_kv(l, "lost", rx.cnt.lost_frames);
        put_kv(l, "seq_err", rx.cnt.wrong_sequence);
        put_kv(l, "stale", rx.cnt.stale_events);
        end(l);
    }
}

void ms_golden_codec_emit(void (*emit_line)(void *ctx, const char *line), void *ctx)
{
    line_t l;
    l.n = 0;
    l.emit = emit_line;
    l.ctx = ctx;
    begin(&l, "golden_codec version=1");
    end(&l);
    demands(&l);
    speeds(&l);
    wheels(&l);
    status_hb(&l);
    bad_frames(&l);
    e2e(&l);
    begin(&l, "end");
    end(&l);
}
