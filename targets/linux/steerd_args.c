/* steerd_args.c - steerd's command line (sim/ms_cli option table) and its
 * steering configuration (sim/ms_steercfg, sim/ms_nodecfg). */
#include <stdio.h>
#include <string.h>

#include "ms_aws.h"
#include "ms_cli.h"
#include "ms_nodecfg.h"
#include "ms_steercfg.h"
#include "steerd.h"

static void usage(FILE *f)
{
    fprintf(f,
            "usage: steerd --can IFACE [options]\n"
            "The multisteer real-time steering node (protocol: data/multisteer.dbc, docs/can.md).\n"
            "\n"
            "  --can IFACE         SocketCAN interface (e.g. vcan0), or 'mem' for the in-memory\n"
            "                      bus with a built-in vehicle stimulus (no kernel CAN needed)\n"
            "  --period-us N       cycle period, %u..%u us (default 10000 = 100 Hz);\n"
            "                      also the core's step length\n"
            "  --trigger MODE      'period' (fixed period, default) or 'rx' (one step per\n"
            "                      received demand frame; watchdog steps after the timeout)\n"
            "  --config FILE       maximum wheel angles from a steering-configuration file\n"
            "                      (steeropt's best.cfg, as steersim --config; format in\n"
            "                      sim/ms_cfgfile.h: format = multisteer-maxangles 1, L1..R4)\n"
            "  --angles L1,..,L4,R1,..,R4\n"
            "                      maximum wheel angles, deg, thesis signs (left turn), as\n"
            "                      steersim --angles; instead of --config (default: the original)\n"
            "  --node-config FILE  the node's settings, key = value lines:\n"
            "                        demand_timeout_us, speed_timeout_us  (1000..10000000)\n"
            "                        max_delta (1..15)  heartbeat_period_us (1000..10000000)\n"
            "                        max_angles_mdeg = L1,..,L4,R1,..,R4  (thesis signs, mdeg;\n"
            "                        not together with --config or --angles)\n"
            "                        aws_strategy = fade|fade-low|fade-high|phase|locked and\n"
            "                        aws_fade_start_kmh, aws_fade_end_kmh, aws_hysteresis_kmh,\n"
            "                        aws_inphase_start_kmh, aws_inphase_end_kmh (0..300),\n"
            "                        aws_inphase_gain ((0, 1]): the steering strategy (docs/steering.md)\n"
            "  --strategy NAME     the steering strategy by name (as aws_strategy; not together with\n"
            "                      --node-config): fade (default), fade-low, fade-high, phase, locked\n"
            "  --log FILE          one key=value line per sent wheel command (temp + rename at exit)\n"
            "  --cycles N          stop after N steps (default 0: run until SIGINT/SIGTERM)\n"
            "  --no-rt             do not try mlockall / SCHED_FIFO\n"
            "  --priority N        SCHED_FIFO priority 1..99 (default 80)\n"
            "  --help              this text\n"
            "\n"
            "At exit prints key=value counters (frames, E2E faults, overruns, latency) and a table.\n"
            "Exit status: 0 after a clean stop, 1 on a runtime error, 2 on a usage error.\n",
            PERIOD_MIN_US, PERIOD_MAX_US);
}

static void help(FILE *f, const void *ctx)
{
    (void)ctx;
    usage(f);
}

int parse_args(int argc, char **argv, options *o)
{
    *o = (options){ .can = NULL, .period_us = 10000u, .trigger = TRIG_PERIOD, .config = NULL, .node_config = NULL,
                    .angles = NULL, .strategy = NULL, .log = NULL, .cycles = 0, .no_rt = false, .priority = 80 };
    int trigger = 0, no_rt = 0;
    unsigned period = o->period_us, priority = 80;
    const ms_opt opts[] = {
        { .name = "--can", .kind = MS_OPT_STRING, .dst = &o->can, .allowed = "an interface name or 'mem'" },
        { .name = "--period-us", .kind = MS_OPT_UINT, .dst = &period, .ulo = PERIOD_MIN_US, .uhi = PERIOD_MAX_US },
        { .name = "--trigger", .kind = MS_OPT_CHOICE, .dst = &trigger, .allowed = "period, rx" },
        { .name = "--config", .kind = MS_OPT_STRING, .dst = &o->config },
        { .name = "--node-config", .kind = MS_OPT_STRING, .dst = &o->node_config },
        { .name = "--angles", .kind = MS_OPT_STRING, .dst = &o->angles },
        { .name = "--strategy", .kind = MS_OPT_STRING, .dst = &o->strategy },
        { .name = "--log", .kind = MS_OPT_STRING, .dst = &o->log },
        { .name = "--cycles", .kind = MS_OPT_U64, .dst = &o->cycles, .ulo = 0, .uhi = UINT32_MAX },
        { .name = "--no-rt", .kind = MS_OPT_FLAG, .dst = &no_rt },
        { .name = "--priority", .kind = MS_OPT_UINT, .dst = &priority, .ulo = 1, .uhi = 99 },
    };
    const int r = ms_cli_parse("steerd", argc, argv, 1, opts, sizeof opts / sizeof opts[0], help, NULL, NULL);
    if (r)
        return r;
    o->period_us = (uint32_t)period;
    o->trigger = trigger ? TRIG_RX : TRIG_PERIOD;
    o->no_rt = no_rt != 0;
    o->priority = (int)priority;
    if (!o->can) {
        fprintf(stderr, "steerd: --can IFACE is required (see --help)\n");
        return MS_CLI_USAGE;
    }
    if (o->config && o->angles) {
        fprintf(stderr, "steerd: give --angles or --config, not both\n");
        return MS_CLI_USAGE;
    }
    if (o->strategy && o->node_config) {
        fprintf(stderr, "steerd: give --strategy or --node-config, not both (in the file: aws_strategy = %s)\n",
                o->strategy);
        return MS_CLI_USAGE;
    }
    return 0;
}

/* The steering configuration: the node settings of --node-config, then the
 * maximum angles of --config (steeropt's best.cfg) or --angles, which must not
 * also come from the node settings; the node drives the reference 8x8
 * (ms_cfg_original's geometry).  0 on success, else -1 after a message. */
int load_steering(const options *o, ms_steer_cfg *cfg, ms_steer_params *par, ms_node_cfg *ncfg)
{
    bool node_angles = false;
    int32_t mdeg[2 * MS_MAX_AXLES];
    char err[1600];
    if (o->strategy && ms_aws_preset(o->strategy, par) != 0) {
        fprintf(stderr, "steerd: --strategy = '%s' is not allowed (allowed: %s)\n", o->strategy, ms_aws_preset_names());
        return -1;
    }
    if (o->node_config &&
        ms_nodecfg_load(o->node_config, cfg->n_axles, par, ncfg, mdeg, &node_angles, err, sizeof err) != 0) {
        fprintf(stderr, "steerd: --node-config: %s\n", err);
        return -1;
    }
    if (o->config || o->angles) {
        const char *opt = o->config ? "--config" : "--angles";
        if (node_angles) {
            fprintf(stderr, "steerd: %s and max_angles_mdeg in --node-config %s both give the maximum angles: "
                            "give them once\n", opt, o->node_config);
            return -1;
        }
        if (ms_steercfg_from_args(o->angles, o->config, cfg->n_axles, NULL, mdeg, err, sizeof err) != 0) {
            fprintf(stderr, "steerd: %s\n", err);
            static const char *const node_keys[] = { "'max_angles_mdeg'", "'demand_timeout_us'",
                                                     "'speed_timeout_us'", "'max_delta'", "'heartbeat_period_us'" };
            for (size_t k = 0; o->config && k < sizeof node_keys / sizeof node_keys[0]; k++)
                if (strstr(err, node_keys[k])) {
                    fprintf(stderr, "steerd: (the node's own key = value settings go to --node-config FILE)\n");
                    break;
                }
            return -1;
        }
    } else if (!node_angles) {
        return 0;   /* the original configuration */
    }
    /* As steersim and steerplant apply them; validation (and its message) follows in main. */
    ms_steercfg_apply(cfg, mdeg);
    return 0;
}

