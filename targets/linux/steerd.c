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
#include <sched.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>

#include "ms_atomic_file.h"
#include "ms_cli.h"
#include "ms_steercfg.h"
#include "steerd.h"

volatile sig_atomic_t g_stop;  /* set by the signal handler only */

static void on_signal(int sig)
{
    (void)sig;
    g_stop = 1;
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
    const int pr = parse_args(argc, argv, &d.opt);
    if (pr)
        return pr == MS_CLI_HELP ? 0 : pr;

    /* the log's path is checked before the node starts (not at its end) */
    const char *const log_path[1] = {d.opt.log}, *const log_opt[1] = {"--log"};
    if (ms_cli_outputs_ok("steerd", log_path, log_opt, 1))
        return 2;
    ms_steer_cfg cfg = ms_cfg_original;
    ms_steer_params par = ms_steer_params_default;
    ms_node_cfg ncfg = ms_node_cfg_default;
    par.step_us = d.opt.period_us;
    if (load_steering(&d.opt, &cfg, &par, &ncfg) != 0)
        return 2;
    ms_cfg_result cres;
    if (ms_config_validate(&cfg, &cres) != MS_CFG_OK) {
        char why[400];
        ms_steercfg_error_text(&cfg, &cres, why, sizeof why);
        fprintf(stderr, "steerd: configuration: %s\n", why);
        return 2;
    }
    ms_node_init_result nr = ms_node_runner_init(&d.run, &cfg, &par, &ncfg);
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
