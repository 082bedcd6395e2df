/* test_steercfg.c - sim/ms_steercfg and sim/ms_nodecfg: the one path from
 * maximum angles (--angles, --config, max_angles_mdeg) to the steering
 * configuration, and its one range policy. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "ms_cfgfile.h"
#include "ms_nodecfg.h"
#include "ms_steercfg.h"
#include "ms_test.h"

static const int32_t orig[8] = { -27000, -13700, 13700, 27000, -23000, -8390, 8390, 23000 };

static void test_policy(void)
{
    int32_t m = 0;
    MS_CHECK_EQ_INT(ms_maxangle_deg_to_mdeg(-8.39, &m), 0);
    MS_CHECK_EQ_INT(m, -8390);
    MS_CHECK_EQ_INT(ms_maxangle_deg_to_mdeg(90.0, &m), 0);
    MS_CHECK_EQ_INT(ms_maxangle_deg_to_mdeg(-90.0, &m), 0);
    MS_CHECK_EQ_INT(ms_maxangle_deg_to_mdeg(90.001, &m), -1);
    MS_CHECK_EQ_INT(ms_maxangle_deg_to_mdeg(1e300, &m), -1);
    MS_CHECK_EQ_INT(ms_maxangle_deg_to_mdeg(27.0005, &m), -2);   /* refused, not rounded */
}

static void test_parse_deg(void)
{
    int32_t m[8];
    char err[600];
    MS_CHECK_EQ_INT(ms_steercfg_parse_deg("-27,-13.7,13.7,27,-23,-8.39,8.39,23", 4, m, err, sizeof err), 0);
    MS_CHECK(!memcmp(m, orig, sizeof orig));
    MS_CHECK_EQ_INT(ms_steercfg_parse_deg("1,2,3", 4, m, err, sizeof err), -1);
    MS_CHECK_MSG(strstr(err, "--angles has 3 values, the vehicle needs 8"), "%s", err);
    MS_CHECK_EQ_INT(ms_steercfg_parse_deg("1,2,3,4,5,6,7,8,9,10,11,12,13", 4, m, err, sizeof err), -1);
    MS_CHECK_MSG(strstr(err, "more than 12 values"), "%s", err);
    MS_CHECK_EQ_INT(ms_steercfg_parse_deg("-27,x,13.7,27,-23,-8.39,8.39,23", 4, m, err, sizeof err), -1);
    MS_CHECK_MSG(strstr(err, "--angles = '-27,x,") && strstr(err, "value 2 ('x')"), "%s", err);
    MS_CHECK_EQ_INT(ms_steercfg_parse_deg("-27,-13.7,13.7,91,-23,-8.39,8.39,23", 4, m, err, sizeof err), -1);
    MS_CHECK_MSG(strstr(err, "within [-90, 90]"), "%s", err);
    MS_CHECK_EQ_INT(ms_steercfg_parse_deg("-27.0001,-13.7,13.7,27,-23,-8.39,8.39,23", 4, m, err, sizeof err), -1);
    MS_CHECK_EQ_INT(ms_steercfg_parse_deg("-27,-13.7,13.7,27,-23,-8.39,8.39,", 4, m, err, sizeof err), -1);
}

static void test_parse_mdeg(void)
{
    int32_t m[8];
    char err[600];
    MS_CHECK_EQ_INT(ms_steercfg_parse_mdeg("-27000, -13700,13700,27000, -23000,-8390,8390,23000", 4, m, err,
                                           sizeof err), 0);
    MS_CHECK(!memcmp(m, orig, sizeof orig));
    MS_CHECK_EQ_INT(ms_steercfg_parse_mdeg("-27000,-13700,13700,27000", 4, m, err, sizeof err), -1);
    MS_CHECK_MSG(strstr(err, "4 values given, 8 expected"), "%s", err);
    MS_CHECK_EQ_INT(ms_steercfg_parse_mdeg("-90001,-13700,13700,27000,-23000,-8390,8390,23000", 4, m, err,
                                           sizeof err), -1);
    MS_CHECK_MSG(strstr(err, "[-90000, 90000]"), "%s", err);
}

/* The file and the command line follow the same policy. */
static void test_file_same_policy(void)
{
    ms_maxangles ma;
    char err[600];
    const char *ok = "format = multisteer-maxangles 1\naxles = 1\nL1 = -90\nR1 = -10.125\n";
    MS_CHECK_EQ_INT(ms_cfgfile_parse(ok, "t", &ma, err, sizeof err), 0);
    MS_CHECK_EQ_INT(ma.thesis_mdeg[0], -90000);
    MS_CHECK_EQ_INT(ms_cfgfile_parse("format = multisteer-maxangles 1\naxles = 1\nL1 = -90.5\nR1 = -10\n", "t", &ma,
                                     err, sizeof err), -1);
    MS_CHECK_MSG(strstr(err, "[-90, 90]"), "%s", err);
    MS_CHECK_EQ_INT(ms_cfgfile_parse("format = multisteer-maxangles 1\naxles = 1\nL1 = -9.0005\nR1 = -1\n", "t", &ma,
                                     err, sizeof err), -1);
    MS_CHECK_MSG(strstr(err, "3 decimals"), "%s", err);
}

static void test_from_args(void)
{
    int32_t m[8];
    char err[900];
    MS_CHECK_EQ_INT(ms_steercfg_from_args("1,2,3,4,5,6,7,8", "x.cfg", 4, orig, m, err, sizeof err), -1);
    MS_CHECK_MSG(strstr(err, "give --angles or --config, not both"), "%s", err);
    MS_CHECK_EQ_INT(ms_steercfg_from_args(NULL, NULL, 4, orig, m, err, sizeof err), 0);
    MS_CHECK(!memcmp(m, orig, sizeof orig));
    MS_CHECK_EQ_INT(ms_steercfg_from_args(NULL, NULL, 3, NULL, m, err, sizeof err), -1);
    MS_CHECK_MSG(strstr(err, "give --angles (6 values) or --config"), "%s", err);
    char path[] = "/tmp/ms_test_steercfg_XXXXXX";
    int fd = mkstemp(path);
    MS_CHECK(fd >= 0);
    FILE *f = fdopen(fd, "w");
    fputs("format = multisteer-maxangles 1\naxles = 1\nL1 = -20\nR1 = -15\n", f);
    fclose(f);
    MS_CHECK_EQ_INT(ms_steercfg_from_args(NULL, path, 4, orig, m, err, sizeof err), -1);
    MS_CHECK_MSG(strstr(err, "has 1 axles, the vehicle 4"), "%s", err);
    MS_CHECK_EQ_INT(ms_steercfg_from_args(NULL, path, 1, NULL, m, err, sizeof err), 0);
    MS_CHECK(m[0] == -20000 && m[1] == -15000);
    unlink(path);
}

/* The reference vehicle with the original maxima is ms_cfg_original; an axle
 * with both maxima 0 is unsteered; the validation text names the stops. */
static void test_vehicle_config(void)
{
    ms_steer_cfg c;
    ms_cfg_result r;
    MS_CHECK_EQ_INT(ms_steercfg_for_vehicle(&ms_vehicle_ref8x8, orig, &c, &r), MS_CFG_OK);
    MS_CHECK(!memcmp(&c, &ms_cfg_original, sizeof c));
    int32_t m[8];
    memcpy(m, orig, sizeof m);
    m[2] = m[6] = 0;
    MS_CHECK_EQ_INT(ms_steercfg_for_vehicle(&ms_vehicle_ref8x8, m, &c, &r), MS_CFG_OK);
    MS_CHECK(!c.axle[2].steered && c.axle[3].steered);
    m[0] = -85000;
    MS_CHECK_EQ_INT(ms_steercfg_for_vehicle(&ms_vehicle_ref8x8, m, &c, &r), MS_CFG_E_BEYOND_MECH);
    char txt[300];
    ms_steercfg_error_text(&c, &r, txt, sizeof txt);
    MS_CHECK_MSG(strstr(txt, "axle[0].max_inner_rad") && strstr(txt, "85.000 deg") && strstr(txt, "32.000"), "%s", txt);
    /* steerd's path: the maxima applied to ms_cfg_original give the same configuration */
    ms_steer_cfg d = ms_cfg_original;
    memcpy(m, orig, sizeof m);
    m[3] = 26000;
    ms_steercfg_apply(&d, m);
    MS_CHECK_EQ_INT(ms_steercfg_for_vehicle(&ms_vehicle_ref8x8, m, &c, &r), MS_CFG_OK);
    MS_CHECK(!memcmp(&c, &d, sizeof c));
}

static void test_nodecfg(void)
{
    char path[] = "/tmp/ms_test_nodecfg_XXXXXX";
    int fd = mkstemp(path);
    MS_CHECK(fd >= 0);
    FILE *f = fdopen(fd, "w");
    fputs("# node\ndemand_timeout_us = 80000 # 80 ms\nmax_delta=3\nmax_angles_mdeg = -27000,-13700,13700,27000,"
          " -23000,-8390,8390,23000\n", f);
    fclose(f);
    ms_steer_params p = ms_steer_params_default;
    ms_node_cfg n = ms_node_cfg_default;
    int32_t m[8];
    bool had = false;
    char err[1600];
    MS_CHECK_EQ_INT(ms_nodecfg_load(path, 4, &p, &n, m, &had, err, sizeof err), 0);
    MS_CHECK(had && !memcmp(m, orig, sizeof orig));
    MS_CHECK_EQ_INT(p.demand_timeout_us, 80000);
    MS_CHECK_EQ_INT(p.speed_timeout_us, ms_steer_params_default.speed_timeout_us);
    MS_CHECK_EQ_INT(n.max_delta, 3);
    f = fopen(path, "w");
    fputs("heartbeat_period_us = 999\n", f);
    fclose(f);
    MS_CHECK_EQ_INT(ms_nodecfg_load(path, 4, &p, &n, m, &had, err, sizeof err), -1);
    MS_CHECK_MSG(strstr(err, ":1: heartbeat_period_us: '999' is not an integer in [1000, 10000000]"), "%s", err);
    f = fopen(path, "w");
    fputs("\nmax_detla = 3\n", f);
    fclose(f);
    MS_CHECK_EQ_INT(ms_nodecfg_load(path, 4, &p, &n, m, &had, err, sizeof err), -1);
    MS_CHECK_MSG(strstr(err, ":2: max_detla: unknown key"), "%s", err);
    unlink(path);
    MS_CHECK_EQ_INT(ms_nodecfg_load(path, 4, &p, &n, m, &had, err, sizeof err), -1);
    MS_CHECK_MSG(strstr(err, "cannot open"), "%s", err);
}

int main(void)
{
    MS_RUN(test_policy);
    MS_RUN(test_parse_deg);
    MS_RUN(test_parse_mdeg);
    MS_RUN(test_file_same_policy);
    MS_RUN(test_from_args);
    MS_RUN(test_vehicle_config);
    MS_RUN(test_nodecfg);
    return ms_test_finish();
}
