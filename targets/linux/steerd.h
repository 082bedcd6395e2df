/* steerd.h - the parts of build/steerd (docs/can.md): options, the state the
 * loop touches, the loops, the summary.
 *
 *   steerd.c         main: configuration, log, bus, real-time set-up, run, summary
 *   steerd_args.c    the command line (sim/ms_cli) and the steering configuration
 *   steerd_loop.c    the period and rx loops over the node runner (targets/node)
 *   steerd_report.c  the key=value summary, latency statistics
 */
#ifndef STEERD_H
#define STEERD_H

#include <signal.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include "linux/ms_hal_linux.h"
#include "mem/ms_hal_mem.h"
#include "ms_node_runner.h"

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
    const char *strategy;         /* --strategy NAME: a named steering strategy (sim/ms_aws.h) */
    const char *log;
    uint64_t cycles;              /* 0: until SIGINT/SIGTERM */
    bool no_rt;
    int priority;
} options;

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
    ms_node_runner run;           /* the node and its period over the HAL (targets/node) */
    uint64_t step_t;              /* time of the step being sent (for the log) */
    FILE *log;
    char *log_buf;
    uint32_t *lat_hist;           /* [LAT_MAX_US + 1] */
    uint64_t lat_n, lat_max;
    uint64_t steps, watchdog_steps, overruns;
    uint64_t t0_us;
    bool rt_mlock, rt_fifo;
} steerd;


/* Set by the signal handler only: the loops end at their next check. */
extern volatile sig_atomic_t g_stop;

/* The command line into *o: 0, MS_CLI_HELP (printed) or MS_CLI_USAGE (message printed). */
int parse_args(int argc, char **argv, options *o);

/* The steering configuration of o (--node-config, --config / --angles) into
 * cfg, par, ncfg; 0, or -1 after a message. */
int load_steering(const options *o, ms_steer_cfg *cfg, ms_steer_params *par, ms_node_cfg *ncfg);

/* The monotonic time of the node's HAL. */
uint64_t now_us(const steerd *d);

/* The two loops (until SIGINT/SIGTERM or --cycles). */
void loop_period(steerd *d);
void loop_rx(steerd *d);

/* One latency sample (us) into the histogram. */
void lat_record(steerd *d, uint64_t us);

/* The key=value summary and the table (stdout). */
void summary(steerd *d);

#endif
