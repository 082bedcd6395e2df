/* sockcan_smoke.c - proves the vcan the HIL tests run on is a real SocketCAN stack.
 *
 * Run on a vcan interface (argv[1], default $MS_VCAN or vcan0): raw sockets
 * open and bind, 1000 frames sent on one socket arrive on another complete,
 * in order and byte-exact, the sender does not see its own frames by default,
 * an exact-id CAN_RAW_FILTER passes only its id, and an extended-id frame
 * keeps its flag.  Prints the test protocol's PASS/FAIL lines; the HIL script
 * runs it inside the guest (the development kernel has no AF_CAN at all).
 */
#define _DEFAULT_SOURCE 1 /* struct ifreq (net/if.h) is outside POSIX */
#include <errno.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

static int n_fail;

static void result(const char *name, int ok, const char *why)
{
    if (ok) {
        printf("PASS %s\n", name);
    } else {
        printf("FAIL %s: %s\n", name, why);
        n_fail++;
    }
    fflush(stdout);
}

/* Open a raw CAN socket bound to ifname; -1 with errno on failure. */
static int open_raw(const char *ifname)
{
    int s = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    if (s < 0) return -1;
    struct ifreq ifr;
    memset(&ifr, 0, sizeof ifr);
    snprintf(ifr.ifr_name, sizeof ifr.ifr_name, "%s", ifname);
    if (ioctl(s, SIOCGIFINDEX, &ifr) < 0) { int e = errno; close(s); errno = e; return -1; }
    struct sockaddr_can addr;
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = ifr.ifr_ifindex;
    if (bind(s, (struct sockaddr *)&addr, sizeof addr) < 0) { int e = errno; close(s); errno = e; return -1; }
    return s;
}

/* Receive one frame within timeout_ms: 1 got one, 0 timeout, -1 error. */
static int recv_frame(int s, struct can_frame *f, int timeout_ms)
{
    struct pollfd p = { .fd = s, .events = POLLIN, .revents = 0 };
    int r = poll(&p, 1, timeout_ms);
    if (r <= 0) return r;
    ssize_t n = read(s, f, sizeof *f);
    return n == (ssize_t)sizeof *f ? 1 : -1;
}

static void fill(struct can_frame *f, unsigned i)
{
    memset(f, 0, sizeof *f);
    f->can_id = 0x100u + (i % 0x400u);
    f->can_dlc = (unsigned char)(i % 9u);
    for (unsigned k = 0; k < f->can_dlc; k++) f->data[k] = (unsigned char)(i * 7u + k);
}

int main(int argc, char **argv)
{
    if (argc > 1 && (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h"))) {
        printf("usage: sockcan_smoke [IFNAME]\n"
               "SocketCAN checks on IFNAME (default $MS_VCAN or vcan0): raw sockets bind, 1000 frames\n"
               "arrive complete and in order, no own echo, exact filter, extended ids.\n"
               "Prints PASS/FAIL lines; exit 0 when all pass.\n");
        return 0;
    }
    for (int i = 1; i < argc; i++)
        if (argv[i][0] == '-') {
            fprintf(stderr, "sockcan_smoke: unknown option '%s' (usage: sockcan_smoke [IFNAME])\n", argv[i]);
            return 2;
        }
    if (argc > 2) {
        fprintf(stderr, "sockcan_smoke: unexpected argument '%s' (usage: sockcan_smoke [IFNAME])\n", argv[2]);
        return 2;
    }
    const char *ifname = argc > 1 ? argv[1] : (getenv("MS_VCAN") ? getenv("MS_VCAN") : "vcan0");
    char why[256];
    int tx = open_raw(ifname), rx = open_raw(ifname);
    snprintf(why, sizeof why, "socket/bind on %s: %s", ifname, strerror(errno));
    result("sockcan_open_bind", tx >= 0 && rx >= 0, why);
    if (tx < 0 || rx < 0) return 1;

    /* 1000 frames in batches of 50: a raw socket's default receive buffer
     * holds only ~280 frames (skb truesize), so the reader drains between
     * batches as any real node must. */
    enum { N = 1000, BATCH = 50 };
    unsigned bad = 0, got = 0, sent = 0;
    for (unsigned b0 = 0; b0 < N && !bad; b0 += BATCH) {
        for (unsigned i = b0; i < b0 + BATCH; i++) {
            struct can_frame f;
            fill(&f, i);
            if (write(tx, &f, sizeof f) != (ssize_t)sizeof f) { bad++; break; }
            sent++;
        }
        for (unsigned i = b0; i < b0 + BATCH && !bad; i++) {
            struct can_frame f, want;
            fill(&want, i);
            if (recv_frame(rx, &f, 2000) != 1) { bad++; break; }
            got++;
            if (f.can_id != want.can_id || f.can_dlc != want.can_dlc ||
                memcmp(f.data, want.data, want.can_dlc) != 0)
                bad++;
        }
    }
    snprintf(why, sizeof why, "%u sent, %u of %d received, %u lost/differ", sent, got, N, bad);
    result("sockcan_1000_frames_in_order", got == N && bad == 0, why);

    /* The sender must not receive its own frames (CAN_RAW_RECV_OWN_MSGS off). */
    struct can_frame f;
    int own = recv_frame(tx, &f, 100);
    result("sockcan_no_own_echo", own == 0, "the sending socket received a frame");

    /* Exact-id filter on a third socket. */
    int fs = open_raw(ifname);
    struct can_filter flt = { .can_id = 0x321u, .can_mask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG };
    int ok = fs >= 0 && setsockopt(fs, SOL_CAN_RAW, CAN_RAW_FILTER, &flt, sizeof flt) == 0;
    if (ok) {
        struct can_frame a, b;
        memset(&a, 0, sizeof a); a.can_id = 0x320u; a.can_dlc = 1;
        memset(&b, 0, sizeof b); b.can_id = 0x321u; b.can_dlc = 2; b.data[0] = 0xAB;
        ok = write(tx, &a, sizeof a) == (ssize_t)sizeof a && write(tx, &b, sizeof b) == (ssize_t)sizeof b;
        ok = ok && recv_frame(fs, &f, 2000) == 1 && f.can_id == 0x321u && f.data[0] == 0xAB;
        ok = ok && recv_frame(fs, &f, 100) == 0;
    }
    result("sockcan_exact_filter", ok, "the filtered socket saw the wrong frames");

    /* Extended ids survive. */
    while (recv_frame(rx, &f, 0) == 1) {}
    struct can_frame e;
    memset(&e, 0, sizeof e);
    e.can_id = 0x18DAF110u | CAN_EFF_FLAG; e.can_dlc = 8;
    ok = write(tx, &e, sizeof e) == (ssize_t)sizeof e && recv_frame(rx, &f, 2000) == 1 && f.can_id == e.can_id;
    result("sockcan_extended_id", ok, "extended frame lost or its id/flag changed");

    close(tx); close(rx);
    if (fs >= 0) close(fs);
    return n_fail ? 1 : 0;
}
