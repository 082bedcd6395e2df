/* ms_nodecfg.c - the node's settings file, see ms_nodecfg.h. */
#include "ms_nodecfg.h"

#include <errno.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ms_aws.h"
#include "ms_steercfg.h"
#include "ms_textfile.h"

/* An integer lo..hi; 0, or -1 with "field: 'text' is not an integer in [lo, hi]". */
static int parse_range(const char *field, const char *s, uint64_t lo, uint64_t hi, uint64_t *out, char *err,
                       size_t errlen)
{
    char *end;
    errno = 0;
    const unsigned long long v = strtoull(s, &end, 10);
    if (errno || end == s || *end || s[0] == '-' || v < lo || v > hi) {
        snprintf(err, errlen, "%s: '%s' is not an integer in [%" PRIu64 ", %" PRIu64 "]", field, s, lo, hi);
        return -1;
    }
    *out = v;
    return 0;
}

int ms_nodecfg_load(const char *path, unsigned n_axles, ms_steer_params *par, ms_node_cfg *ncfg, int32_t *mdeg,
                    bool *had_angles, char *err, size_t errlen)
{
    char *text = ms_read_text_file(path, err, errlen);
    if (!text)
        return -1;
    const char *pos = text;
    char line[1024];
    int lineno = 0, rc = 0, got;
    ms_aws_keys aws;   /* the strategy's keys apply together at the end (order-independent) */
    ms_aws_keys_init(&aws);
    unsigned aws_idx = 0;
    while (rc == 0 && (got = ms_text_next_line(&pos, line, sizeof line)) != 0) {
        lineno++;
        if (got < 0) {
            snprintf(err, errlen, "%s:%d: line longer than %zu characters", path, lineno, sizeof line - 1);
            rc = -1;
            break;
        }
        char *hash = strchr(line, '#');
        if (hash)
            *hash = '\0';
        char *s = ms_text_trim(line), *key, *val;
        if (!*s)
            continue;
        if (ms_text_key_value(s, &key, &val) != 0) {
            snprintf(err, errlen, "%s:%d: expected 'key = value'", path, lineno);
            rc = -1;
            break;
        }
        char field[1400];  /* path + key: long enough that nothing is cut */
        snprintf(field, sizeof field, "%.256s:%d: %.1000s", path, lineno, key);
        uint64_t v = 0;
        if (!strcmp(key, "max_angles_mdeg")) {
            char why[600];
            if (ms_steercfg_parse_mdeg(val, n_axles, mdeg, why, sizeof why) != 0) {
                snprintf(err, errlen, "%s: %s", field, why);
                rc = -1;
            } else {
                *had_angles = true;
            }
        } else if (!strcmp(key, "demand_timeout_us")) {
            if (!(rc = parse_range(field, val, 1000, 10000000, &v, err, errlen)))
                par->demand_timeout_us = (uint32_t)v;
        } else if (!strcmp(key, "speed_timeout_us")) {
            if (!(rc = parse_range(field, val, 1000, 10000000, &v, err, errlen)))
                par->speed_timeout_us = (uint32_t)v;
        } else if (!strcmp(key, "max_delta")) {
            if (!(rc = parse_range(field, val, 1, 15, &v, err, errlen)))
                ncfg->max_delta = (uint8_t)v;
        } else if (!strcmp(key, "heartbeat_period_us")) {
            if (!(rc = parse_range(field, val, 1000, 10000000, &v, err, errlen)))
                ncfg->heartbeat_period_us = (uint32_t)v;
        } else if (ms_aws_is_key(key, &aws_idx)) {
            rc = ms_aws_keys_parse(&aws, aws_idx, (unsigned)lineno, val, field, err, errlen);
        } else {
            snprintf(err, errlen, "%s: unknown key (allowed: max_angles_mdeg, demand_timeout_us, "
                                  "speed_timeout_us, max_delta, heartbeat_period_us, aws_strategy, "
                                  "aws_fade_start_kmh, aws_fade_end_kmh, aws_hysteresis_kmh, aws_inphase_start_kmh, "
                                  "aws_inphase_end_kmh, aws_inphase_gain)", field);
            rc = -1;
        }
    }
    if (rc == 0)
        rc = ms_aws_keys_apply(&aws, par, path, err, errlen);
    free(text);
    return rc;
}
