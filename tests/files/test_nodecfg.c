/* test_nodecfg.c - sim/ms_nodecfg: the node's settings file under the file-input policy. */
#include <stdio.h>
#include <string.h>

#include "ms_nodecfg.h"
#include "ms_test.h"

static int parse(const char *text, ms_steer_params *p, ms_node_cfg *c, int32_t *mdeg, bool *had, char *err,
                 size_t len)
{
    *p = ms_steer_params_default;
    *c = ms_node_cfg_default;
    *had = false;
    return ms_nodecfg_parse(text, "n.cfg", 4, p, c, mdeg, had, err, len);
}

/* Every key read, comments and blanks skipped, the angles only when given. */
static void test_keys_read(void)
{
    ms_steer_params p;
    ms_node_cfg c;
    int32_t m[12] = {0};
    bool had;
    char err[512] = "";
    MS_CHECK_MSG(parse("# node\ndemand_timeout_us = 80000 # ms\n\nspeed_timeout_us=2000\nmax_delta = 3\n"
                       "heartbeat_period_us = 50000\nmax_angles_mdeg = -27000,-13700, 13700,27000,-23000,-8390,8390,23000\n",
                       &p, &c, m, &had, err, sizeof err) == 0, "%s", err);
    MS_CHECK_EQ_INT(p.demand_timeout_us, 80000);
    MS_CHECK_EQ_INT(p.speed_timeout_us, 2000);
    MS_CHECK_EQ_INT(c.max_delta, 3);
    MS_CHECK_EQ_INT(c.heartbeat_period_us, 50000);
    MS_CHECK(had && m[0] == -27000 && m[7] == 23000);
    MS_CHECK(parse("", &p, &c, m, &had, err, sizeof err) == 0 && !had);
}

/* Refused, with the line and the key: duplicates, hex, signs, ranges, a count, a
 * line too long (the tail of a comment never becomes a setting), unknown keys. */
static void test_refused(void)
{
    static char longline[1200];
    memset(longline, 0, sizeof longline);
    strcpy(longline, "# ");
    memset(longline + 2, 'x', 1030);
    strcat(longline, "max_delta = 3\n");
    static const struct {
        const char *text, *expect;
    } cases[] = {
        {"max_delta = 2\nmax_delta = 3\n", "n.cfg:2: max_delta: given twice (first on line 1)"},
        {"max_delta = 0x3\n", "max_delta: '0x3' is not an integer in [1, 15]"},
        {"max_delta = +3\n", "is not an integer"},
        {"demand_timeout_us = 999\n", "[1000, 10000000]"},
        {"max_angles_mdeg = 1,2,3,4\n", "4 values given, 8 expected"},
        {"max_angles_mdeg = 1,2,3,4,5,6,7,8.5\n", "not a list of integers"},
        {"max_angles_mdeg = 1,2,3,4,5,6,7,0x8\n", "not a list of integers"},
        {"max_angles_mdeg = 1,2,3,4,5,6,7,90001\n", "not a list of integers"},
        {longline, "n.cfg:1: line longer than 1023 characters"},
        {"speed = 3\n", "unknown key"},
        {"max_delta 3\n", "expected 'key = value'"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        ms_steer_params p;
        ms_node_cfg c;
        int32_t m[12];
        bool had;
        char err[1600] = "";
        MS_CHECK_MSG(parse(cases[i].text, &p, &c, m, &had, err, sizeof err) == -1, "case %zu accepted", i);
        MS_CHECK_MSG(strstr(err, cases[i].expect) != NULL, "case %zu: '%s' lacks '%s'", i, err, cases[i].expect);
        MS_CHECK(c.max_delta == ms_node_cfg_default.max_delta);   /* nothing applied on error */
    }
}

/* The file goes through the input policy: a directory and a device are refused. */
static void test_load_policy(void)
{
    ms_steer_params p = ms_steer_params_default;
    ms_node_cfg c = ms_node_cfg_default;
    int32_t m[12];
    bool had = false;
    char err[1600];
    MS_CHECK(ms_nodecfg_load("/tmp", 4, &p, &c, m, &had, err, sizeof err) == -1 && strstr(err, "a directory"));
    MS_CHECK(ms_nodecfg_load("/dev/zero", 4, &p, &c, m, &had, err, sizeof err) == -1 &&
             strstr(err, "a character device"));
}

int main(void)
{
    MS_RUN(test_keys_read);
    MS_RUN(test_refused);
    MS_RUN(test_load_policy);
    return ms_test_finish();
}
