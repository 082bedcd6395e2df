/* test_strategy_bus.c - a steering strategy end to end: from a node
 * configuration file (sim/ms_nodecfg, the file steerd reads) through the node
 * runner (targets/node, steerd's and the ECU image's period) onto the
 * in-memory bus and back as decoded wheel commands.
 *
 *   - a file naming a strategy gives the core's parameter set of that
 *     strategy bit for bit (the ECU image's built-in ones, targets/ecu/ecu_config.c);
 *     single keys replace single fields in any order; every bad value is named;
 *   - over the bus, every wheel command of a speed sweep 0 -> 100 -> 0 km/h
 *     equals the in-process core's with the same parameters after the bus
 *     encoding; with the counter- to in-phase strategy the rear axles steer
 *     against the front at low speed and with it above 60 km/h; with the
 *     default strategy they are at 0 there; locked: never. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "mem/ms_hal_mem.h"
#include "ms_aws.h"
#include "ms_node_runner.h"
#include "ms_nodecfg.h"
#include "ms_proto.h"
#include "ms_test.h"

static char dir[] = "/tmp/ms_strategy_XXXXXX";

/* Write text to a file in dir and load it as a node configuration over the defaults. */
static int load(const char *text, ms_steer_params *par, char *err, size_t errlen)
{
    char path[256];
    snprintf(path, sizeof path, "%s/node.cfg", dir);
    FILE *f = fopen(path, "w");
    if (!f)
        return -2;
    fputs(text, f);
    fclose(f);
    *par = ms_steer_params_default;
    ms_node_cfg ncfg = ms_node_cfg_default;
    int32_t mdeg[2 * MS_MAX_AXLES];
    bool angles = false;
    return ms_nodecfg_load(path, 4, par, &ncfg, mdeg, &angles, err, errlen);
}

static void test_file_gives_the_core_parameters(void)
{
    ms_steer_params p;
    char err[2000];
    MS_CHECK_EQ_INT(load("aws_strategy = phase\n", &p, err, sizeof err), 0);
    MS_CHECK(memcmp(&p, &ms_steer_params_phase, sizeof p) == 0);
    MS_CHECK_EQ_INT(load("aws_strategy = locked   # the rear axles never steer\n", &p, err, sizeof err), 0);
    MS_CHECK(memcmp(&p, &ms_steer_params_locked, sizeof p) == 0);
    MS_CHECK_EQ_INT(load("aws_strategy = fade\n", &p, err, sizeof err), 0);
    MS_CHECK(memcmp(&p, &ms_steer_params_default, sizeof p) == 0);
    /* the named strategies of the command lines are the same sets */
    p = ms_steer_params_default;
    MS_CHECK_EQ_INT(ms_aws_preset("phase", &p), 0);
    MS_CHECK(memcmp(&p, &ms_steer_params_phase, sizeof p) == 0);
    MS_CHECK_EQ_INT(ms_aws_preset("locked", &p), 0);
    MS_CHECK(memcmp(&p, &ms_steer_params_locked, sizeof p) == 0);
    MS_CHECK(strcmp(ms_aws_preset_of(&ms_steer_params_phase), "phase") == 0);
    MS_CHECK(strcmp(ms_aws_preset_of(&ms_steer_params_default), "fade") == 0);
    /* single keys after or before the name: the same result */
    ms_steer_params q;
    MS_CHECK_EQ_INT(load("aws_inphase_gain = 0.5\naws_strategy = phase\naws_fade_start_kmh = 15.5\n", &p, err,
                         sizeof err), 0);
    MS_CHECK_EQ_INT(load("aws_strategy = phase\naws_fade_start_kmh = 15.5\naws_inphase_gain = 0.5\n", &q, err,
                         sizeof err), 0);
    MS_CHECK(memcmp(&p, &q, sizeof p) == 0);
    MS_CHECK_EQ_INT(p.aws_inphase_gain, MS_Q29_ONE / 2);
    MS_CHECK_EQ_INT(p.aws_fade_start_mps, MS_Q16_KMH_MILLI(15500));
    MS_CHECK(ms_aws_preset_of(&p) == NULL);
    /* the other node keys still work beside them */
    MS_CHECK_EQ_INT(load("demand_timeout_us = 80000\naws_strategy = locked\n", &p, err, sizeof err), 0);
    MS_CHECK_EQ_INT(p.demand_timeout_us, 80000);
    MS_CHECK_EQ_INT(p.aws_strategy, MS_AWS_LOCKED);
    /* bad values: the key and what is allowed */
    struct { const char *text, *want; } bad[] = {
        { "aws_strategy = sideways\n", "aws_strategy: 'sideways' is not a strategy (allowed: fade, fade-low" },
        { "aws_strategy = phase\naws_strategy = fade\n", "given twice (first on line 1)" },
        { "aws_inphase_gain = 0\n", "aws_inphase_gain: '0' is not allowed (allowed: a number in (0, 1]" },
        { "aws_inphase_gain = 1.5\n", "aws_inphase_gain: '1.5' is not allowed" },
        { "aws_fade_end_kmh = 40.0001\n", "aws_fade_end_kmh: '40.0001' is not allowed (allowed: km/h in [0, 300] with "
                                          "at most 3 decimals)" },
        { "aws_fade_end_kmh = -1\n", "aws_fade_end_kmh: '-1' is not allowed" },
        { "aws_strategy = phase\naws_inphase_end_kmh = 30\n",
          ":2: aws_inphase_end_kmh: the schedule is not allowed (phase (custom): counter-phase 1 -> 0 over 20..40 km/h, "
          "in phase 0 -> -0.25 over 40..30 km/h, hysteresis 3 km/h; allowed: aws_inphase_end_kmh > "
          "aws_inphase_start_kmh)" },
        { "aws_fade_start_kmh = 50\n", "aws_fade_end_kmh (from the defaults): the schedule is not allowed" },
        { "aws_hysteresis_kmh = 25\n", ":1: aws_hysteresis_kmh: the schedule is not allowed" },
        { "aws_inphase_speed = 3\n", "unknown key (allowed: max_angles_mdeg" },
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        err[0] = '\0';
        MS_CHECK_EQ_INT(load(bad[i].text, &p, err, sizeof err), -1);
        MS_CHECK_MSG(strstr(err, bad[i].want) != NULL, "case %zu: message '%s' lacks '%s'", i, err, bad[i].want);
    }
}

static ms_mem_bus bus;
static ms_hal plant, node_hal;
static ms_node_runner run;

/* One sweep over the bus with the strategy of text; the rear axle's sign per
 * speed band and the largest difference to the in-process core. */
typedef struct {
    unsigned mismatches, steps;
    int rear_sign_low, rear_sign_high;    /* sign of axle 4's left wheel vs the front's, below 15 / above 62 km/h
                                           * (0: always 0 there; 9: both signs) */
    bool rear_zero_between;               /* axle 4 at 0 somewhere in 40..60 km/h rising */
    ms_q29_t max_rear_high;               /* largest |axle 4| above 62 km/h */
} sweep_result;

static sweep_result sweep(const char *text)
{
    sweep_result res = { 0, 0, 0, 0, false, 0 };
    ms_steer_params par;
    char err[2000];
    MS_CHECK_EQ_INT(load(text, &par, err, sizeof err), 0);
    ms_mem_bus_init(&bus);
    ms_mem_bus_add_node(&bus, &plant, NULL);
    ms_mem_bus_add_node(&bus, &node_hal, NULL);
    MS_CHECK_EQ_INT(ms_node_runner_init(&run, &ms_cfg_original, &par, &ms_node_cfg_default), MS_NODE_OK);
    ms_steer ref;
    MS_CHECK_EQ_INT(ms_steer_init(&ref, &ms_cfg_original, &par), MS_STEER_OK);
    res.rear_sign_low = res.rear_sign_high = 0;
    const unsigned n = 2000;   /* 20 s: 0 -> 100 km/h in 10 s and back */
    for (unsigned k = 0; k < n; k++) {
        const uint32_t now = (k + 1u) * par.step_us;
        ms_mem_bus_set_time(&bus, now);
        const double kmh = k < n / 2 ? k * 0.1 : (n - k) * 0.1;
        const ms_q16_t v = MS_Q16_KMH_MILLI((int32_t)(kmh * 1000.0 + 0.5));
        const ms_q29_t demand = MS_Q29_ONE / 4;   /* a left turn, Ackermann */
        ms_can_frame f;
        const ms_msg_speed s = { .valid = true, .speed_mps = v, .seq = (uint16_t)k };
        const ms_msg_demand d = { .kind = MS_DEMAND_FRACTION, .mapping = MS_MAP_ACKERMANN, .demand = demand,
                                  .seq = (uint16_t)k };
        ms_proto_encode_speed(&s, (uint8_t)k, &f);
        ms_hal_can_send(&plant, &f);
        ms_proto_encode_demand(&d, (uint8_t)k, &f);
        ms_hal_can_send(&plant, &f);
        (void)ms_node_runner_receive(&run, &node_hal, now, 16, false);
        (void)ms_node_runner_step(&run, &node_hal, now, NULL, NULL);
        const ms_steer_input in = { MS_DEMAND_FRACTION, demand, now, true, v, now, MS_MAP_ACKERMANN };
        ms_steer_output o;
        (void)ms_steer_step(&ref, &in, now, &o);
        ms_q29_t bus_angle[MS_MAX_AXLES][2] = { { 0 } };
        while (ms_hal_can_recv(&plant, &f) == MS_HAL_OK) {
            uint8_t ax;
            ms_msg_wheel w;
            if (ms_proto_decode_wheel(&f, &ax, &w) == MS_PROTO_OK && ax < MS_MAX_AXLES) {
                bus_angle[ax][0] = w.angle_rad[0];
                bus_angle[ax][1] = w.angle_rad[1];
            }
        }
        for (unsigned a = 0; a < 4; a++)
            for (unsigned side = 0; side < 2; side++)
                res.mismatches += bus_angle[a][side] != ms_proto_wheel_angle_on_bus(o.angle_rad[a][side]);
        const ms_q29_t front = bus_angle[0][MS_LEFT], rear = bus_angle[3][MS_LEFT];
        const int sign = rear == 0 ? 0 : ((rear > 0) == (front > 0) ? 1 : -1);
        if (k > 100 && kmh < 15.0 && k < n / 2)
            res.rear_sign_low = res.rear_sign_low == 0 || res.rear_sign_low == sign ? sign : 9;
        if (kmh > 62.0 && sign != 0) {   /* the sign wherever the rear axles steer */
            res.rear_sign_high = res.rear_sign_high == 0 || res.rear_sign_high == sign ? sign : 9;
            const ms_q29_t m = rear < 0 ? -rear : rear;
            if (m > res.max_rear_high)
                res.max_rear_high = m;
        }
        if (k < n / 2 && kmh > 40.0 && kmh < 60.0 && rear == 0)
            res.rear_zero_between = true;
        res.steps++;
    }
    MS_CHECK_EQ_INT(ms_node_counts(&run.node)->demand_used, n);
    MS_CHECK_EQ_INT(ms_node_counts(&run.node)->safe_steps, 0);
    return res;
}

static void test_strategies_over_the_bus(void)
{
    sweep_result r = sweep("aws_strategy = phase\n");
    MS_CHECK_EQ_INT(r.mismatches, 0);
    MS_CHECK_EQ_INT(r.rear_sign_low, -1);    /* counter-phase while manoeuvring */
    MS_CHECK_EQ_INT(r.rear_sign_high, 1);    /* in phase at speed */
    MS_CHECK(r.max_rear_high > 0);
    r = sweep("aws_strategy = fade\n");
    MS_CHECK_EQ_INT(r.mismatches, 0);
    MS_CHECK_EQ_INT(r.rear_sign_low, -1);
    MS_CHECK_EQ_INT(r.rear_sign_high, 0);    /* faded out */
    MS_CHECK_EQ_INT(r.max_rear_high, 0);
    MS_CHECK(r.rear_zero_between);
    r = sweep("aws_strategy = locked\n");
    MS_CHECK_EQ_INT(r.mismatches, 0);
    MS_CHECK_EQ_INT(r.rear_sign_low, 0);
    MS_CHECK_EQ_INT(r.rear_sign_high, 0);
    /* the same steering as a custom schedule given key by key */
    r = sweep("aws_strategy = fade\naws_fade_start_kmh = 70\naws_fade_end_kmh = 90\n");
    MS_CHECK_EQ_INT(r.mismatches, 0);
    MS_CHECK_EQ_INT(r.rear_sign_low, -1);
    MS_CHECK_EQ_INT(r.rear_sign_high, -1);   /* still counter-phase up to 90 km/h: the fade speeds are configuration */
    MS_CHECK(r.max_rear_high > 0);
}

int main(void)
{
    if (!mkdtemp(dir)) {
        printf("FAIL test_strategy_bus: cannot create a temp directory\n");
        return 1;
    }
    MS_RUN(test_file_gives_the_core_parameters);
    MS_RUN(test_strategies_over_the_bus);
    char path[256];
    snprintf(path, sizeof path, "%s/node.cfg", dir);
    unlink(path);
    rmdir(dir);
    return ms_test_finish();
}
