/* candump_line.h - parse one line of `candump -L` ("(sec.usec) ifname ID#DATA"). */
#ifndef CANDUMP_LINE_H
#define CANDUMP_LINE_H

#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ms_can_frame.h"

static inline int candump_hex(char c)
{
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

/* Parse a classic-CAN candump -L line into *f (timestamp in us); false when malformed. */
static inline bool candump_parse(const char *line, ms_can_frame *f)
{
    unsigned long sec = 0, usec = 0;
    char ifname[32], body[64];
    memset(f, 0, sizeof *f);
    if (sscanf(line, " (%lu.%lu) %31s %63s", &sec, &usec, ifname, body) != 4) return false;
    const char *h = strchr(body, '#');
    if (h == NULL || h == body) return false;
    size_t idlen = (size_t)(h - body);
    if (idlen != 3 && idlen != 8) return false;
    uint32_t id = 0;
    for (size_t i = 0; i < idlen; i++) {
        int v = candump_hex(body[i]);
        if (v < 0) return false;
        id = (id << 4) | (uint32_t)v;
    }
    f->id = id;
    if (idlen == 8) f->flags |= MS_CAN_FLAG_EXTENDED;
    const char *d = h + 1;
    if (*d == 'R') { f->flags |= MS_CAN_FLAG_RTR; return true; }
    size_t n = strlen(d);
    if (n % 2 != 0 || n > 2u * MS_CAN_MAX_DLC) return false;
    for (size_t i = 0; i < n / 2; i++) {
        int a = candump_hex(d[2 * i]), b = candump_hex(d[2 * i + 1]);
        if (a < 0 || b < 0) return false;
        f->data[i] = (uint8_t)(a * 16 + b);
    }
    f->len = (uint8_t)(n / 2);
    f->timestamp_us = (uint64_t)sec * 1000000u + usec;
    return true;
}

#endif
