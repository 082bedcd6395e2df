/* busmon.c - independent bus monitor for the HIL tests.
 *
 *   busmon --if vcan0 [--ready FILE] [--step-us N] [--max-mdeg L1,..,Ln,R1,..,Rn]
 *   busmon --candump FILE [...]
 *
 * Live: reads every frame on the interface through its own raw socket until
 * SIGINT/SIGTERM; offline: reads a `candump -L` log.  Every frame goes through
 * busmon_check (decode with the protocol table, CRC of steerd's frames, wheel
 * limit and per-step slew checks, safe-state entries).  Prints busmon_* key=value
 * lines; exit 0 when no wheel command broke a limit or a slew rate and every
 * frame of steerd's decoded, 1 otherwise, 2 on usage errors.
 */
#define _DEFAULT_SOURCE 1 /* struct ifreq (net/if.h) is outside POSIX */
#include <errno.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include "busmon_check.h"
#include "candump_line.h"
#include "ms_steer.h"

static volatile sig_atomic_t stop_flag;
static void on_signal(int sig) { (void)sig; stop_flag = 1; }

static void usage(FILE *o)
{
    fprintf(o, "usage: busmon (--if IFNAME | --candump FILE) [--ready FILE] [--step-us N]\n"
               "              [--max-mdeg L1,..,Ln,R1,..,Rn]\n"
               "Decodes every multisteer frame, checks wheel limits and slew rates per command\n"
               "frame, prints busmon_* key=value lines; exit 1 on any violation.\n");
}

static int parse_mdeg(const char *s, ms_steer_cfg *cfg)
{
    int32_t v[2 * MS_MAX_AXLES];
    int n = 0;
    const char *p = s;
    while (*p && n < 2 * MS_MAX_AXLES) {
        char *end;
        long x = strtol(p, &end, 10);
        if (end == p) return -1;
        v[n++] = (int32_t)x;
        p = *end == ',' ? end + 1 : end;
        if (*end != ',' && *end != '\0') return -1;
    }
    if (n != 2 * cfg->n_axles) return -1;
    ms_config_from_thesis_mdeg(cfg, v);
    return 0;
}

static int open_raw(const char *ifname)
{
    int s = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    if (s < 0) return -1;
    struct ifreq ifr;
    memset(&ifr, 0, sizeof ifr);
    snprintf(ifr.ifr_name, sizeof ifr.ifr_name, "%s", ifname);
    struct sockaddr_can a;
    memset(&a, 0, sizeof a);
    a.can_family = AF_CAN;
    if (ioctl(s, SIOCGIFINDEX, &ifr) < 0) { close(s); return -1; }
    a.can_ifindex = ifr.ifr_ifindex;
    /* A large receive buffer: the monitor must not lose frames in bursts
     * (lockstep runs as fast as the bus allows). */
    int rcv = 8 * 1024 * 1024;
    if (setsockopt(s, SOL_SOCKET, SO_RCVBUFFORCE, &rcv, sizeof rcv) != 0)  /* root: beyond rmem_max */
        (void)setsockopt(s, SOL_SOCKET, SO_RCVBUF, &rcv, sizeof rcv);
    if (bind(s, (struct sockaddr *)&a, sizeof a) < 0) { close(s); return -1; }
    return s;
}

int main(int argc, char **argv)
{
    const char *ifname = NULL, *dump = NULL, *ready = NULL;
    long step_us = (long)ms_steer_params_default.step_us;
    ms_steer_cfg cfg = ms_cfg_original;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "--help")) { usage(stdout); return 0; }
        if (v == NULL) {
            static const char *const with_value[] = { "--if", "--can", "--candump", "--ready", "--step-us",
                                                      "--max-mdeg" };
            bool known = false;
            for (size_t k = 0; k < sizeof with_value / sizeof with_value[0]; k++)
                known = known || !strcmp(a, with_value[k]);
            if (known) fprintf(stderr, "busmon: %s needs a value\n", a);
            else fprintf(stderr, "busmon: unknown option '%s' (see --help)\n", a);
            return 2;
        }
        if (!strcmp(a, "--if") || !strcmp(a, "--can")) ifname = v;
        else if (!strcmp(a, "--candump")) dump = v;
        else if (!strcmp(a, "--ready")) ready = v;
        else if (!strcmp(a, "--step-us")) {
            step_us = strtol(v, NULL, 10);
            if (step_us <= 0 || step_us > 1000000) {
                fprintf(stderr, "busmon: --step-us %s: allowed 1..1000000\n", v);
                return 2;
            }
        } else if (!strcmp(a, "--max-mdeg")) {
            if (parse_mdeg(v, &cfg) != 0) {
                fprintf(stderr, "busmon: --max-mdeg %s: need %u integers (thesis millidegrees L1..Ln,R1..Rn)\n",
                        v, 2u * cfg.n_axles);
                return 2;
            }
        } else { fprintf(stderr, "busmon: unknown option '%s'\n", a); usage(stderr); return 2; }
        i++;
    }
    if ((ifname == NULL) == (dump == NULL)) { usage(stderr); return 2; }

    busmon m;
    busmon_init(&m, &cfg, (uint32_t)step_us);
    if (dump) {
        FILE *fp = fopen(dump, "r");
        if (!fp) { fprintf(stderr, "busmon: cannot open %s: %s\n", dump, strerror(errno)); return 2; }
        char line[256];
        ms_can_frame f;
        unsigned long bad = 0;
        while (fgets(line, sizeof line, fp))
            if (candump_parse(line, &f)) busmon_frame(&m, &f); else bad++;
        fclose(fp);
        printf("busmon_unparsed_lines=%lu\n", bad);
    } else {
        int s = open_raw(ifname);
        if (s < 0) { fprintf(stderr, "busmon: raw socket on %s: %s\n", ifname, strerror(errno)); return 2; }
        struct sigaction sa;
        memset(&sa, 0, sizeof sa);
        sa.sa_handler = on_signal;
        sigaction(SIGINT, &sa, NULL);
        sigaction(SIGTERM, &sa, NULL);
        if (ready) {
            FILE *r = fopen(ready, "w");
            if (r) fclose(r);
        }
        /* Drain until a signal, then drain what is still queued. */
        for (;;) {
            struct pollfd p = { .fd = s, .events = POLLIN, .revents = 0 };
            int r = poll(&p, 1, stop_flag ? 0 : 200);
            if (r < 0 && errno == EINTR) continue;
            if (r <= 0) { if (stop_flag) break; continue; }
            struct can_frame cf;
            if (read(s, &cf, sizeof cf) != (ssize_t)sizeof cf) continue;
            ms_can_frame f;
            memset(&f, 0, sizeof f);
            f.id = cf.can_id & ((cf.can_id & CAN_EFF_FLAG) ? CAN_EFF_MASK : CAN_SFF_MASK);
            if (cf.can_id & CAN_EFF_FLAG) f.flags |= MS_CAN_FLAG_EXTENDED;
            if (cf.can_id & CAN_RTR_FLAG) f.flags |= MS_CAN_FLAG_RTR;
            if (cf.can_id & CAN_ERR_FLAG) f.flags |= MS_CAN_FLAG_ERROR;
            f.len = cf.can_dlc > 8 ? 8 : cf.can_dlc;
            memcpy(f.data, cf.data, f.len);
            busmon_frame(&m, &f);
        }
        close(s);
    }
    busmon_print(&m);
    const busmon_stats *st = &m.st;
    int bad = st->limit_violations || st->slew_violations || st->wheel_bad_decode || st->wheel_bad_crc ||
              st->wheel_bad_axle || st->status_bad_decode || st->status_bad_crc || st->heartbeat_bad_decode;
    return bad ? 1 : 0;
}
