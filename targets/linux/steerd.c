/* steerd - the real-time steering node on SocketCAN (docs/can.md).
 *
 * Receives MS_DriverDemand and MS_VehicleSpeed, checks them end to end, runs
 * one steering-core step per cycle and sends the wheel commands, MS_Status
 * and MS_Heartbeat.  Two ways to trigger a cycle:
 *   --trigger period  fixed period on absolute deadlines (clock_nanosleep,
 *                     TIMER_ABSTIME, CLOCK_MONOTONIC); the default;
 *   --trigger rx      one step per received demand frame (lockstep with a
 *                     plant), with a watchdog: after demand_timeout_us of
 *                     silence the node steps every period on its own, so the
 *                     core's supervision drives the safe state.
 * All set-up (memory locking, scheduling, buffers) happens before the loop;
 * the loop itself does not allocate.  `--can mem` runs the same loop on the
 * in-memory bus with a built-in vehicle stimulus (no kernel CAN needed).
 * The maximum angles come from the same steering-configuration file as
 * steersim's and steerplant's (--config, sim/ms_cfgfile.h), the node's own
 * timeouts and E2E settings from --node-config.
 */
#define _GNU_SOURCE
#include <errno.h>
#include <inttypes.h>
#include <limits.h>
#include <math.h>
#include <sched.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include "linux/ms_hal_linux.h"
#include "mem/ms_hal_mem.h"
#include "ms_atomic_file.h"
#include "ms_cfgfile.h"
#include "ms_node.h"
#include "ms_nodecfg.h"
#include "ms_textfile.h"
#include "ms_turn.h"

#define PERIOD_MIN_US 1000u       /* 1 kHz */
#define PERIOD_MAX_US 1000000u
#define LAT_MAX_US 100000u        /* 1 us bins up to 100 ms, then one overflow bin */
#define MAX_RX_PER_CYCLE 256u     /* bounds one cycle's receive work */
#define LOG_BUF_BYTES (1u << 20)

typedef enum { TRIG_PERIOD = 0, TRIG_RX = 1 } trigger_mode;

typedef struct {
    const char *can;
    uint32_t period_us;
    trigger_mode trigger;
    const char *config;           /* multisteer-maxangles file (sim/ms_cfgfile.h) */
    const char *node_config;      /* the node's own key = value settings */
    const char *angles;           /* --angles L1,..,R4, deg, thesis signs */
    const char *log;
    uint64_t cycles;              /* 0: until SIGINT/SIGTERM */
    bool no_rt;
    int priority;
} options;

static volatile sig_atomic_t g_stop;  /* set by the signal handler only */

static void on_signal(int sig)
{
    (void)sig;
    g_stop = 1;
}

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

static int parse_u64(const char *field, const char *s, uint64_t lo, uint64_t hi, uint64_t *out)
{
    uint64_t v = 0;
    if (ms_text_uint(s, lo, hi, &v) != 0) {   /* decimal digits only */
        fprintf(stderr, "steerd: %s: '%s' is not an integer in [%" PRIu64 ", %" PRIu64 "]\n", field, s, lo, hi);
        return -1;
    }
    *out = v;
    return 0;
}

/* The options that take a value (the chain in parse_args): a last argument
 * that is one of them lacks its value, any other is unknown. */
static bool takes_value(const char *a)
{
    static const char *const opts[] = { "--can", "--period-us", "--trigger", "--config",
                                        "--node-config", "--angles", "--log", "--cycles", "--priority" };
    for (size_t k = 0; k < sizeof opts / sizeof opts[0]; k++)
        if (!strcmp(a, opts[k]))
            return true;
    return false;
}

static int parse_args(int argc, char **argv, options *o)
{
    *o = (options){ NULL, 10000u, TRIG_PERIOD, NULL, NULL, NULL, NULL, 0, false, 80 };
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        uint64_t v;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            exit(0);
        }
        if (!strcmp(a, "--no-rt")) {
            o->no_rt = true;
            continue;
        }
        if (i + 1 >= argc) {
            if (takes_value(a))
                fprintf(stderr, "steerd: %s: missing value (see --help)\n", a);
            else
                fprintf(stderr, "steerd: unknown option '%s' (see --help)\n", a);
            return -1;
        }
        const char *val = argv[++i];
        if (!strcmp(a, "--can")) {
            o->can = val;
        } else if (!strcmp(a, "--period-us")) {
            if (parse_u64("--period-us", val, PERIOD_MIN_US, PERIOD_MAX_US, &v))
                return -1;
            o->period_us = (uint32_t)v;
        } else if (!strcmp(a, "--trigger")) {
            if (!strcmp(val, "period"))
                o->trigger = TRIG_PERIOD;
            else if (!strcmp(val, "rx"))
                o->trigger = TRIG_RX;
            else {
                fprintf(stderr, "steerd: --trigger: '%s' is not one of: period, rx\n", val);
                return -1;
            }
        } else if (!strcmp(a, "--config")) {
            o->config = val;
        } else if (!strcmp(a, "--node-config")) {
            o->node_config = val;
        } else if (!strcmp(a, "--angles")) {
            o->angles = val;
        } else if (!strcmp(a, "--log")) {
            o->log = val;
        } else if (!strcmp(a, "--cycles")) {
            if (parse_u64("--cycles", val, 0, UINT32_MAX, &v))
                return -1;
            o->cycles = v;
        } else if (!strcmp(a, "--priority")) {
            if (parse_u64("--priority", val, 1, 99, &v))
                return -1;
            o->priority = (int)v;
        } else {
            fprintf(stderr, "steerd: unknown option '%s' (see --help)\n", a);
            return -1;
        }
    }
    if (!o->can) {
        fprintf(stderr, "steerd: --can IFACE is required (see --help)\n");
        return -1;
    }
    if (o->config && o->angles) {
        fprintf(stderr, "steerd: give --angles or --config, not both\n");
        return -1;
    }
    return 0;
}

/* The node settings file (sim/ms_nodecfg.h, under the file-input policy);
 * *had_angles tells whether it set max_angles_mdeg. */
static int load_node_config(const char *path, ms_steer_cfg *cfg, ms_steer_params *par, ms_node_cfg *ncfg,
                            bool *had_angles)
{
    char err[1600];
    int32_t mdeg[2 * MS_MAX_AXLES];
    if (ms_nodecfg_load(path, cfg->n_axles, par, ncfg, mdeg, had_angles, err, sizeof err) != 0) {
        fprintf(stderr, "steerd: --node-config: %s\n", err);
        return -1;
    }
    if (*had_angles)
        ms_config_from_thesis_mdeg(cfg, mdeg);
    return 0;
}

/* The maximum angles of --angles (deg, thesis signs, as steersim turn) into
 * thesis millidegrees; 0 on success, else -1 after a message. */
static int parse_angles(const char *angles, unsigned nw, int32_t *mdeg)
{
    double d[2 * MS_MAX_AXLES];
    const int got = ms_text_numbers(angles, d, (int)nw);   /* decimal, read whole */
    int bad = got < 0;
    for (int k = 0; k < got; k++)
        bad |= fabs(d[k]) > 60.0;
    if (bad) {
        fprintf(stderr, "steerd: --angles = '%s' is invalid (allowed: %u comma-separated angles in deg, "
                        "|angle| <= 60, order L1..L%u,R1..R%u)\n", angles, nw, nw / 2, nw / 2);
        return -1;
    }
    unsigned n = 0;
    for (; n < (unsigned)got; n++)
        mdeg[n] = (int32_t)lround(d[n] * 1000.0);
    if (n != nw) {
        fprintf(stderr, "steerd: --angles has %u values, the vehicle needs %u (L1..L%u,R1..R%u)\n", n, nw,
                nw / 2, nw / 2);
        return -1;
    }
    return 0;
}

/* The steering configuration: the node settings of --node-config, then the
 * maximum angles of --config (steeropt's best.cfg) or --angles, which must not
 * also come from the node settings; 0 on success, else -1 after a message. */
static int load_steering(const options *o, ms_steer_cfg *cfg, ms_steer_params *par, ms_node_cfg *ncfg)
{
    bool node_angles = false;
    if (o->node_config && load_node_config(o->node_config, cfg, par, ncfg, &node_angles) != 0)
        return -1;
    if (!o->config && !o->angles)
        return 0;
    const char *opt = o->config ? "--config" : "--angles";
    if (node_angles) {
        fprintf(stderr, "steerd: %s and max_angles_mdeg in --node-config %s both give the maximum angles: "
                        "give them once\n", opt, o->node_config);
        return -1;
    }
    /* The node drives the reference 8x8 (ms_cfg_original's geometry). */
    const ms_vehicle_params *vp = &ms_vehicle_ref8x8;
    const unsigned nw = 2u * vp->n_axles;
    int32_t mdeg[2 * MS_MAX_AXLES];
    if (o->config) {
        ms_maxangles ma;
        char err[512];
        if (ms_cfgfile_load(o->config, &ma, err, sizeof err) != 0) {
            fprintf(stderr, "steerd: --config: %s\n", err);
            static const char *const node_keys[] = { "'max_angles_mdeg'", "'demand_timeout_us'",
                                                     "'speed_timeout_us'", "'max_delta'", "'heartbeat_period_us'" };
            for (size_t k = 0; k < sizeof node_keys / sizeof node_keys[0]; k++)
                if (strstr(err, node_keys[k])) {
                    fprintf(stderr, "steerd: (the node's own key = value settings go to --node-config FILE)\n");
                    break;
                }
            return -1;
        }
        if (ma.n_axles != vp->n_axles) {
            fprintf(stderr, "steerd: --config %s has %u axles, the vehicle %u\n", o->config, (unsigned)ma.n_axles,
                    (unsigned)vp->n_axles);
            return -1;
        }
        memcpy(mdeg, ma.thesis_mdeg, nw * sizeof mdeg[0]);
    } else if (parse_angles(o->angles, nw, mdeg) != 0) {
        return -1;
    }
    /* As steersim and steerplant build it; validation (and its message) follows in main. */
    ms_cfg_result cres;
    (void)ms_turn_steer_cfg(vp, mdeg, cfg, &cres);
    return 0;
}

/* Everything the loop touches, allocated once before it starts. */
typedef struct {
    options opt;
    ms_hal hal;
    bool is_mem;
    ms_linux_can lx;
    ms_mem_bus *bus;              /* --can mem */
    ms_hal stim;                  /* the stimulus node on the mem bus */
    uint8_t stim_dctr, stim_sctr;
    uint16_t stim_seq;
    uint64_t stim_rx;
    ms_node node;
    FILE *log;
    char *log_buf;
    uint32_t *lat_hist;           /* [LAT_MAX_US + 1] */
    uint64_t lat_n, lat_max;
    uint64_t steps, watchdog_steps, tx_ok, tx_fail, overruns;
    uint32_t last_bus_events;
    uint64_t t0_us;
    bool rt_mlock, rt_fifo;
} steerd;

static void lat_record(steerd *d, uint64_t us)
{
    d->lat_hist[us > LAT_MAX_US ? LAT_MAX_US : us]++;
    d->lat_n++;
    if (us > d->lat_max)
        d->lat_max = us;
}

static uint64_t lat_quantile(const steerd *d, uint64_t num, uint64_t den)
{
    if (d->lat_n == 0)
        return 0;
    uint64_t rank = (d->lat_n * num + den - 1) / den;  /* nearest-rank */
    if (rank == 0)
        rank = 1;
    uint64_t acc = 0;
    for (uint32_t i = 0; i <= LAT_MAX_US; i++) {
        acc += d->lat_hist[i];
        if (acc >= rank)
            return i;
    }
    return LAT_MAX_US;
}

static uint64_t now_us(const steerd *d)
{
    uint64_t t = 0;
    (void)ms_hal_now_us(&d->hal, &t);
    return t;
}

/* Built-in stimulus for --can mem: 10 km/h and a slow triangle of the demand. */
static void stim_send(steerd *d)
{
    ms_can_frame f;
    ms_msg_speed s = { true, 182044 /* 2.778 m/s */, d->stim_seq };
    if (ms_proto_encode_speed(&s, d->stim_sctr++, &f) == MS_PROTO_OK)
        (void)ms_hal_can_send(&d->stim, &f);
    int32_t ph = (int32_t)(d->stim_seq % 400u);
    int32_t tri = ph < 200 ? ph - 100 : 300 - ph;  /* -100..100 */
    ms_msg_demand m = { MS_DEMAND_FRACTION, MS_MAP_ACKERMANN, (ms_q29_t)(tri * (MS_Q29_ONE / 100)), d->stim_seq };
    if (ms_proto_encode_demand(&m, d->stim_dctr++, &f) == MS_PROTO_OK)
        (void)ms_hal_can_send(&d->stim, &f);
    d->stim_seq++;
    while (ms_hal_can_recv(&d->stim, &f) == MS_HAL_OK)
        d->stim_rx++;
}

static void log_wheel(steerd *d, const ms_can_frame *f, uint64_t t)
{
    uint8_t axle;
    ms_msg_wheel w;
    if (!d->log || ms_proto_decode_wheel(f, &axle, &w) != MS_PROTO_OK)
        return;
    fprintf(d->log, "step=%" PRIu64 " t_us=%" PRIu64 " seq=%u axle=%u counter=%u echo=%u left_raw=%ld right_raw=%ld "
                    "left_rad=%.9f right_rad=%.9f frame=%03X#",
            d->steps, t - d->t0_us, (unsigned)ms_node_demand(&d->node)->seq, (unsigned)axle + 1u,
            (unsigned)ms_e2e_counter_of(f->data), (unsigned)w.demand_counter,
            (long)(w.angle_rad[MS_LEFT] / 128), (long)(w.angle_rad[MS_RIGHT] / 128),
            (double)w.angle_rad[MS_LEFT] / 536870912.0, (double)w.angle_rad[MS_RIGHT] / 536870912.0,
            (unsigned)f->id);
    for (unsigned i = 0; i < f->len; i++)
        fprintf(d->log, "%02X", f->data[i]);
    fputc('\n', d->log);
}

/* One core step at time t and the transmission of its frames. */
static void run_step(steerd *d, uint64_t t)
{
    ms_can_frame out[MS_NODE_MAX_TX];
    size_t k = ms_node_step(&d->node, (uint32_t)t, out);
    for (size_t i = 0; i < k; i++) {
        if (ms_hal_can_send(&d->hal, &out[i]) == MS_HAL_OK) {
            d->tx_ok++;
            log_wheel(d, &out[i], t);
        } else {
            d->tx_fail++;
            ms_node_note_tx_failure(&d->node);
        }
    }
    ms_hal_errors e;
    if (ms_hal_can_get_errors(&d->hal, &e) == MS_HAL_OK) {
        uint32_t ev = e.bus_off + e.error_passive + e.tx_timeout;
        if (ev != d->last_bus_events)
            ms_node_note_bus_error(&d->node);
        d->last_bus_events = ev;
    }
    d->steps++;
}

static bool more_cycles(const steerd *d)
{
    return !g_stop && (d->opt.cycles == 0 || d->steps < d->opt.cycles);
}

static uint64_t rx_time(const ms_can_frame *f, uint64_t now)
{
    /* A kernel timestamp converted from CLOCK_REALTIME can land a few us
     * after our own reading: never let a frame come from the future. */
    return (f->timestamp_us == 0 || f->timestamp_us > now) ? now : f->timestamp_us;
}

static void loop_period(steerd *d)
{
    uint64_t period = d->opt.period_us;
    uint64_t next = now_us(d) + period;
    while (more_cycles(d)) {
        (void)ms_hal_sleep_until_us(&d->hal, next);
        if (g_stop)
            break;
        uint64_t wake = now_us(d);
        if (wake < next)
            continue;  /* woken early by a signal that was not a stop */
        if (d->is_mem)
            stim_send(d);
        ms_can_frame f;
        for (unsigned i = 0; i < MAX_RX_PER_CYCLE && ms_hal_can_recv(&d->hal, &f) == MS_HAL_OK; i++)
            (void)ms_node_rx(&d->node, &f, (uint32_t)rx_time(&f, wake));
        run_step(d, wake);
        uint64_t done = now_us(d);
        lat_record(d, done - next);
        next += period;
        if (done >= next) {
            /* Missed the next deadline: count it once and realign to the grid
             * instead of running a burst of late cycles. */
            d->overruns++;
            ms_node_note_overrun(&d->node);
            next += ((done - next) / period + 1u) * period;
        }
    }
}

static void loop_rx(steerd *d)
{
    uint64_t period = d->opt.period_us;
    uint64_t timeout = d->node.core.par.demand_timeout_us;
    uint64_t wd_next = now_us(d) + timeout + period;
    while (more_cycles(d)) {
        bool readable = true;
        if (d->is_mem)
            stim_send(d);
        else if (ms_linux_can_wait(&d->lx, wd_next, &readable) != MS_HAL_OK)
            break;
        if (g_stop)
            break;
        uint64_t now = now_us(d);
        ms_can_frame f;
        for (unsigned i = 0; readable && i < MAX_RX_PER_CYCLE && more_cycles(d); i++) {
            if (ms_hal_can_recv(&d->hal, &f) != MS_HAL_OK)
                break;
            uint64_t trx = rx_time(&f, now);
            ms_node_rx_result r = ms_node_rx(&d->node, &f, (uint32_t)trx);
            if (r.kind != MS_NODE_RX_DEMAND)
                continue;
            /* Lockstep: each demand frame (used or rejected) gets exactly one step. */
            run_step(d, now_us(d));
            uint64_t done = now_us(d);
            lat_record(d, done - trx);
            if (done - trx > period) {
                d->overruns++;
                ms_node_note_overrun(&d->node);
            }
            wd_next = trx + timeout + period;
            now = done;
        }
        now = now_us(d);
        if (now >= wd_next && more_cycles(d)) {
            /* Silence beyond the demand timeout: step on our own every period,
             * the core sees the stale demand and holds the safe state. */
            run_step(d, now);
            d->watchdog_steps++;
            uint64_t done = now_us(d);
            lat_record(d, done - wd_next);
            wd_next += period;
            if (done >= wd_next) {
                d->overruns++;
                ms_node_note_overrun(&d->node);
                wd_next += ((done - wd_next) / period + 1u) * period;
            }
        }
    }
}

static long status_kb(const char *key)
{
    FILE *f = fopen("/proc/self/status", "r");
    if (!f)
        return -1;
    char line[256];
    long v = -1;
    size_t n = strlen(key);
    while (fgets(line, sizeof line, f))
        if (!strncmp(line, key, n) && line[n] == ':') {
            v = strtol(line + n + 1, NULL, 10);
            break;
        }
    fclose(f);
    return v;
}

static void print_e2e(const ms_node *n, bool speed)
{
    ms_node_counter c[MS_NODE_N_SIGNAL_COUNTERS];
    ms_node_signal_counters(n, speed, c);
    for (unsigned i = 0; i < MS_NODE_N_SIGNAL_COUNTERS; i++)
        printf("%s_%s=%u\n", speed ? "speed" : "demand", c[i].name, c[i].value);
}

static void summary(steerd *d)
{
    const ms_node_counters *c = ms_node_counts(&d->node);
    ms_hal_errors e = { 0 };
    (void)ms_hal_can_get_errors(&d->hal, &e);
    static const uint32_t edges[] = { 10, 20, 50, 100, 200, 500, 1000, 2000, 5000, 10000 };
    uint64_t med = lat_quantile(d, 1, 2), p99 = lat_quantile(d, 99, 100);
    printf("can=%s\ntrigger=%s\nperiod_us=%u\n", d->opt.can, d->opt.trigger == TRIG_RX ? "rx" : "period",
           (unsigned)d->opt.period_us);
    printf("rx_frames=%u\nrx_ignored=%u\ntx_frames=%" PRIu64 "\ntx_failed=%" PRIu64 "\n", c->rx_frames, c->rx_ignored,
           d->tx_ok, d->tx_fail);
    print_e2e(&d->node, false);
    print_e2e(&d->node, true);
    printf("steps=%" PRIu64 "\nsafe_steps=%u\nwatchdog_steps=%" PRIu64 "\noverruns=%" PRIu64 "\nencode_errors=%u\n",
           d->steps, c->safe_steps, d->watchdog_steps, d->overruns, c->encode_errors);
    printf("hal_rx_overflow=%u\nhal_tx_retries=%u\nhal_tx_dropped=%u\nhal_tx_timeout=%u\nhal_error_warning=%u\n"
           "hal_error_passive=%u\nhal_bus_off=%u\nhal_error_frames=%u\n",
           e.rx_overflow, e.tx_retries, e.tx_dropped, e.tx_timeout, e.error_warning, e.error_passive, e.bus_off,
           e.error_frames);
    printf("latency_samples=%" PRIu64 "\nlatency_median_us=%" PRIu64 "\nlatency_p99_us=%" PRIu64
           "\nlatency_max_us=%" PRIu64 "\n", d->lat_n, med, p99, d->lat_max);
    uint64_t lo = 0;
    uint64_t bins[sizeof edges / sizeof edges[0] + 1] = { 0 };
    for (uint32_t i = 0; i <= LAT_MAX_US; i++) {
        size_t b = 0;
        while (b < sizeof edges / sizeof edges[0] && i >= edges[b])
            b++;
        bins[b] += d->lat_hist[i];
    }
    for (size_t b = 0; b <= sizeof edges / sizeof edges[0]; b++) {
        if (b < sizeof edges / sizeof edges[0])
            printf("latency_hist_%" PRIu64 "_%u_us=%" PRIu64 "\n", lo, (unsigned)edges[b], bins[b]);
        else
            printf("latency_hist_%" PRIu64 "_inf_us=%" PRIu64 "\n", lo, bins[b]);
        if (b < sizeof edges / sizeof edges[0])
            lo = edges[b];
    }
    printf("rt_mlockall=%d\nrt_sched_fifo=%d\nrss_kb=%ld\nrss_peak_kb=%ld\n", d->rt_mlock, d->rt_fifo,
           status_kb("VmRSS"), status_kb("VmHWM"));
    if (d->is_mem)
        printf("stimulus_rx_frames=%" PRIu64 "\n", d->stim_rx);
    printf("\n  %-22s %12s %12s\n", "", "demand", "speed");
    const ms_e2e_counters *a = &d->node.demand_rx.cnt, *s = &d->node.speed_rx.cnt;
    printf("  %-22s %12u %12u\n  %-22s %12u %12u\n  %-22s %12u %12u\n  %-22s %12u %12u\n  %-22s %12u %12u\n"
           "  %-22s %12u %12u\n  %-22s %12u %12u\n",
           "accepted", c->demand_used, c->speed_used, "wrong CRC", a->wrong_crc, s->wrong_crc, "repeated", a->repeated, s->repeated,
           "lost (frames)", a->lost_frames, s->lost_frames, "wrong sequence", a->wrong_sequence, s->wrong_sequence,
           "out of range", c->demand_invalid, c->speed_invalid, "stale events", c->demand_stale_events,
           c->speed_stale_events);
    printf("  steps %" PRIu64 " (safe %u, watchdog %" PRIu64 "), overruns %" PRIu64 ", frames tx %" PRIu64
           " (failed %" PRIu64 "), latency median %" PRIu64 " us, p99 %" PRIu64 " us, max %" PRIu64 " us\n",
           d->steps, c->safe_steps, d->watchdog_steps, d->overruns, d->tx_ok, d->tx_fail, med, p99, d->lat_max);
}

static void setup_rt(steerd *d)
{
    if (d->opt.no_rt)
        return;
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0)
        d->rt_mlock = true;
    else
        fprintf(stderr, "steerd: warning: mlockall failed (%s): page faults may delay cycles; carrying on\n",
                strerror(errno));
    struct sched_param sp;
    memset(&sp, 0, sizeof sp);
    sp.sched_priority = d->opt.priority;
    if (sched_setscheduler(0, SCHED_FIFO, &sp) == 0)
        d->rt_fifo = true;
    else
        fprintf(stderr, "steerd: warning: SCHED_FIFO priority %d not permitted (%s): running with normal "
                        "scheduling; carrying on\n", d->opt.priority, strerror(errno));
    /* Touch the stack the loop will use, so its pages are resident and locked. */
    volatile char stack[64 * 1024];
    for (size_t i = 0; i < sizeof stack; i += 4096)
        stack[i] = 0;
}

static int open_can(steerd *d)
{
    if (!strcmp(d->opt.can, "mem")) {
        d->is_mem = true;
        d->bus = malloc(sizeof *d->bus);
        if (!d->bus)
            return -1;
        ms_mem_bus_init(d->bus);
        ms_mem_bus_set_clock(d->bus, ms_linux_clock_now, ms_linux_clock_sleep_until, NULL);
        if (ms_mem_bus_add_node(d->bus, &d->hal, NULL) != MS_HAL_OK ||
            ms_mem_bus_add_node(d->bus, &d->stim, NULL) != MS_HAL_OK)
            return -1;
        return 0;
    }
    ms_hal_status st = ms_linux_can_open(&d->lx, d->opt.can);
    if (st != MS_HAL_OK) {
        int en = d->lx.last_errno;
        fprintf(stderr, "steerd: cannot open CAN interface '%s': %s failed: %s\n", d->opt.can,
                d->lx.last_call ? d->lx.last_call : "open", strerror(en));
        if (st == MS_HAL_ENOTSUP)
            fprintf(stderr, "steerd: this kernel has no SocketCAN support (AF_CAN); run on a kernel with "
                            "CONFIG_CAN / CAN_RAW, e.g. in the HIL guest (tests/hil/vcan_vm.sh)\n");
        else if (en == ENODEV)
            fprintf(stderr, "steerd: no interface '%s'; for a virtual bus: modprobe vcan; ip link add dev %s "
                            "type vcan; ip link set up %s\n", d->opt.can, d->opt.can, d->opt.can);
        return -1;
    }
    d->hal = ms_linux_hal(&d->lx);
    return 0;
}

int main(int argc, char **argv)
{
    static steerd d;  /* one instance; static so the loop never touches a fresh stack frame for it */
    char aerr[600];
    if (ms_text_args_ok(argc, argv, aerr, sizeof aerr) != 0) {
        fprintf(stderr, "steerd: %s\n", aerr);
        return 2;
    }
    if (parse_args(argc, argv, &d.opt) != 0)
        return 2;
    /* the log's path is checked before the node starts (not at its end) */
    if (d.opt.log && ms_atomic_check_target(d.opt.log, aerr, sizeof aerr) != 0) {
        fprintf(stderr, "steerd: --log: %s: %s\n", d.opt.log, aerr);
        return 2;
    }

    ms_steer_cfg cfg = ms_cfg_original;
    ms_steer_params par = ms_steer_params_default;
    ms_node_cfg ncfg = ms_node_cfg_default;
    par.step_us = d.opt.period_us;
    if (load_steering(&d.opt, &cfg, &par, &ncfg) != 0)
        return 2;
    ms_cfg_result cres;
    if (ms_config_validate(&cfg, &cres) != MS_CFG_OK) {
        fprintf(stderr, "steerd: configuration: %s: %s", cres.field ? cres.field : "?",
                ms_config_error_name(cres.code));
        if (cres.code == MS_CFG_E_BEYOND_MECH && cres.axle < cfg.n_axles) {
            const ms_axle_cfg *ax = &cfg.axle[cres.axle];
            double q = 180.0 / 3.14159265358979323846 / 536870912.0;
            fprintf(stderr, " (inner %.3f deg, outer %.3f deg; allowed within +-%.3f / +-%.3f deg)",
                    ax->max_inner_rad * q, ax->max_outer_rad * q, ax->wheel[MS_LEFT].mech_limit_rad * q,
                    ax->wheel[MS_RIGHT].mech_limit_rad * q);
        }
        fputc('\n', stderr);
        return 2;
    }
    ms_node_init_result nr = ms_node_init(&d.node, &cfg, &par, &ncfg);
    if (nr != MS_NODE_OK) {
        fprintf(stderr, "steerd: node initialisation failed (%s)\n",
                nr == MS_NODE_E_PARAMS ? "core parameters: check --period-us and the timeouts" : "node configuration");
        return 2;
    }

    d.lat_hist = calloc(LAT_MAX_US + 1u, sizeof *d.lat_hist);
    if (!d.lat_hist) {
        fprintf(stderr, "steerd: out of memory\n");
        return 1;
    }
    ms_atomic_file log_file = { 0 };
    if (d.opt.log) {
        if (ms_atomic_open(&log_file, d.opt.log) != 0) {
            const int e = errno;
            fprintf(stderr, "steerd: --log: cannot create a temp file for '%s': %s\n", d.opt.log, ms_atomic_strerror(e));
            return e == ENAMETOOLONG ? 2 : 1;
        }
        d.log = log_file.f;
        d.log_buf = malloc(LOG_BUF_BYTES);
        if (!d.log_buf) {
            ms_atomic_abort(&log_file);
            fprintf(stderr, "steerd: --log: out of memory for the log buffer\n");
            return 1;
        }
        /* A large buffer set now: the loop's fprintf calls then only copy. */
        setvbuf(d.log, d.log_buf, _IOFBF, LOG_BUF_BYTES);
    }

    if (open_can(&d) != 0) {
        ms_atomic_abort(&log_file);   /* no run, no log: leave no temp file behind */
        return 1;
    }
    const uint32_t ids[] = { MS_ID_DEMAND, MS_ID_SPEED };
    if (ms_hal_can_set_filters(&d.hal, ids, 2) != MS_HAL_OK)
        fprintf(stderr, "steerd: warning: cannot install receive filters; the node ignores other frames itself\n");

    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);   /* no SA_RESTART: sleeps and polls return at once */
    sigaction(SIGTERM, &sa, NULL);

    setup_rt(&d);
    d.t0_us = now_us(&d);
    fprintf(stderr, "steerd: running on %s, %s trigger, period %u us%s\n", d.opt.can,
            d.opt.trigger == TRIG_RX ? "rx" : "period", (unsigned)d.opt.period_us,
            d.opt.cycles ? "" : " (SIGINT/SIGTERM to stop)");
    if (d.opt.trigger == TRIG_RX)
        loop_rx(&d);
    else
        loop_period(&d);

    int rc = 0;
    if (d.log) {
        if (ms_atomic_commit(&log_file) != 0) {
            fprintf(stderr, "steerd: --log: cannot write '%s': %s\n", d.opt.log, ms_atomic_strerror(errno));
            rc = 1;
        }
        d.log = NULL;
    }
    summary(&d);
    if (!d.is_mem)
        ms_linux_can_close(&d.lx);
    free(d.log_buf);
    free(d.lat_hist);
    free(d.bus);
    return rc;
}
