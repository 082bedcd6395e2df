/* ms_nodecfg.c - the node's settings file, see ms_nodecfg.h. */
#include "ms_nodecfg.h"

#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ms_steercfg.h"
#include "ms_textfile.h"

static const char *const keys[] = {"max_angles_mdeg", "demand_timeout_us", "speed_timeout_us", "max_delta",
                                   "heartbeat_period_us"};
#define N_KEYS (sizeof keys / sizeof keys[0])

/* An integer lo..hi; 0, or -1 with "field: 'text' is not an integer in [lo, hi]". */
static int parse_range(const char *field, const char *s, uint64_t lo, uint64_t hi, uint64_t *out, char *err,
                       size_t errlen)
{
    if (ms_text_uint(s, lo, hi, out) != 0) {
        snprintf(err, errlen, "%s: '%s' is not an integer in [%" PRIu64 ", %" PRIu64 "]", field, s, lo, hi);
        return -1;
    }
    return 0;
}

int ms_nodecfg_parse(const char *text, const char *name, unsigned n_axles, ms_steer_params *par, ms_node_cfg *ncfg,
                     int32_t *mdeg, bool *had_angles, char *err, size_t errlen)
{
    if (n_axles < 1 || n_axles > MS_MAX_AXLES) {
        snprintf(err, errlen, "%s: %u axles (allowed: 1..%d)", name, n_axles, MS_MAX_AXLES);
        return -1;
    }
    ms_steer_params p = *par;
    ms_node_cfg c = *ncfg;
    int32_t m[2 * MS_MAX_AXLES];
    bool angles = false;
    unsigned seen[N_KEYS] = {0};
    const char *pos = text;
    char line[1024];
    int lineno = 0, got;
    while ((got = ms_text_next_line(&pos, line, sizeof line)) != 0) {
        lineno++;
        if (got < 0) {
            snprintf(err, errlen, "%s:%d: line longer than %zu characters", name, lineno, sizeof line - 1);
            return -1;
        }
        char *hash = strchr(line, '#');
        if (hash)
            *hash = '\0';
        char *s = ms_text_trim(line), *key, *val;
        if (!*s)
            continue;
        if (ms_text_key_value(s, &key, &val) != 0) {
            snprintf(err, errlen, "%s:%d: expected 'key = value', got '%s'", name, lineno, s);
            return -1;
        }
        char field[1400];   /* name + key: long enough that nothing is cut */
        snprintf(field, sizeof field, "%.256s:%d: %.1000s", name, lineno, key);
        size_t k = 0;
        while (k < N_KEYS && strcmp(key, keys[k]))
            k++;
        if (k == N_KEYS) {
            snprintf(err, errlen, "%s: unknown key (allowed: max_angles_mdeg, demand_timeout_us, speed_timeout_us, "
                                  "max_delta, heartbeat_period_us)", field);
            return -1;
        }
        if (seen[k]) {
            snprintf(err, errlen, "%s: given twice (first on line %u)", field, seen[k]);
            return -1;
        }
        seen[k] = (unsigned)lineno;
        uint64_t v = 0;
        switch (k) {
        case 0:
            {
                char why[600];
                if (ms_steercfg_parse_mdeg(val, n_axles, m, why, sizeof why) != 0)   /* the one angle policy */
                    return ms_text_errf(err, errlen, "%s: %s", field, why);
            }
            angles = true;
            break;
        case 1:
            if (parse_range(field, val, 1000, 10000000, &v, err, errlen))
                return -1;
            p.demand_timeout_us = (uint32_t)v;
            break;
        case 2:
            if (parse_range(field, val, 1000, 10000000, &v, err, errlen))
                return -1;
            p.speed_timeout_us = (uint32_t)v;
            break;
        case 3:
            if (parse_range(field, val, 1, 15, &v, err, errlen))
                return -1;
            c.max_delta = (uint8_t)v;
            break;
        default:
            if (parse_range(field, val, 1000, 10000000, &v, err, errlen))
                return -1;
            c.heartbeat_period_us = (uint32_t)v;
            break;
        }
    }
    *par = p;
    *ncfg = c;
    if (angles) {
        memcpy(mdeg, m, 2u * n_axles * sizeof *mdeg);
        *had_angles = true;
    }
    return 0;
}

int ms_nodecfg_load(const char *path, unsigned n_axles, ms_steer_params *par, ms_node_cfg *ncfg, int32_t *mdeg,
                    bool *had_angles, char *err, size_t errlen)
{
    char *text = ms_read_text_file(path, err, errlen);
    if (!text)
        return -1;
    char vis[512];
    const int rc = ms_nodecfg_parse(text, ms_text_visible(path, vis, sizeof vis), n_axles, par, ncfg, mdeg,
                                    had_angles, err, errlen);
    free(text);
    return rc;
}
