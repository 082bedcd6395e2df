/* mkframe.c - print a multisteer frame in cansend's ID#DATA form (test tool).
 *
 *   mkframe demand FRACTION COUNTER [bad-crc]
 *   mkframe speed MPS COUNTER [bad-crc]
 *
 * Encodes with the protocol codec (E2E CRC and alive counter included), so the
 * HIL test can feed steerd through can-utils' cansend; "bad-crc" flips one CRC bit.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ms_proto.h"

#define MKFRAME_USAGE "usage: mkframe demand FRACTION COUNTER [bad-crc] | mkframe speed MPS COUNTER [bad-crc]\n"

int main(int argc, char **argv)
{
    if (argc == 2 && (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h"))) {
        printf(MKFRAME_USAGE "Prints the frame as cansend's ID#DATA (E2E CRC and alive counter included);\n"
               "bad-crc flips one CRC bit.\n");
        return 0;
    }
    /* a leading '-' is an option (none but --help): negative numbers come after the message name */
    if (argc >= 2 && argv[1][0] == '-') {
        fprintf(stderr, "mkframe: unknown option '%s' (see --help)\n", argv[1]);
        return 2;
    }
    if (argc < 4 || argc > 5) {
        fprintf(stderr, MKFRAME_USAGE);
        return 2;
    }
    double v = strtod(argv[2], NULL);
    long c = strtol(argv[3], NULL, 10);
    if (c < 0 || c > 15) { fprintf(stderr, "mkframe: COUNTER '%s': allowed 0..15\n", argv[3]); return 2; }
    ms_can_frame f;
    ms_proto_status st;
    if (!strcmp(argv[1], "demand")) {
        ms_msg_demand d = { .kind = MS_DEMAND_FRACTION, .mapping = MS_MAP_LINEAR,
                            .demand = (ms_q29_t)lround(v * 536870912.0), .seq = (uint16_t)c };
        st = ms_proto_encode_demand(&d, (uint8_t)c, &f);
    } else if (!strcmp(argv[1], "speed")) {
        ms_msg_speed s = { .valid = true, .speed_mps = (ms_q16_t)lround(v * 65536.0), .seq = (uint16_t)c };
        st = ms_proto_encode_speed(&s, (uint8_t)c, &f);
    } else {
        fprintf(stderr, "mkframe: message '%s': allowed demand, speed\n", argv[1]);
        return 2;
    }
    if (st != MS_PROTO_OK) { fprintf(stderr, "mkframe: %s\n", ms_proto_status_name(st)); return 2; }
    if (argc == 5) {
        if (strcmp(argv[4], "bad-crc")) { fprintf(stderr, "mkframe: '%s': allowed bad-crc\n", argv[4]); return 2; }
        f.data[0] ^= 0x01u;
    }
    printf("%03X#", (unsigned)f.id);
    for (unsigned i = 0; i < f.len; i++) printf("%02X", f.data[i]);
    printf("\n");
    return 0;
}
