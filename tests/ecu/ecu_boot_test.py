#!/usr/bin/python3
"""ecu_boot_test.py - the production STM32F407 image on QEMU's netduinoplus2 board.

The netduinoplus2 is an STM32F405: the same Cortex-M4F core, memory map and
peripheral addresses as the F407.  QEMU models no CAN controller and leaves
RCC, the flash interface, PWR, GPIO and the IWDG as logged unimplemented
devices (reads 0, writes logged by `-d unimp`); it has no crystal, so the
image must take its HSI fallback.  The image is observed only from outside:

  * QEMU's gdb stub (remote serial protocol over a unix socket): the image's
    diagnostic block `ecu_diag` (targets/ecu/ecu_diag.h), core registers,
    the NVIC/SCB/MPU registers, the vector table, the no-init fault record;
    TIM2 of the SoC (unused by the image, modelled by QEMU) as a stopwatch
    of virtual time since reset (-icount shift=0: 1 ns per instruction);
  * QEMU's `-d unimp,guest_errors` log: the RCC, flash interface, IWDG and
    CAN register writes in the order the image made them.

Checks, one PASS/FAIL line each (tests/run_tests.sh protocol): the first
complete node period within the watchdog's shortest timeout; the clock tree
sequence and its HSI fallback; watchdog started, configured and fed once per
period; CAN init failure reported and retried with a doubling, capped
back-off while the node keeps stepping; NVIC priorities, fault enables, MPU
guard and the full vector table; then a thread-stack overflow injected
through the debugger: recorded by the MemManage handler, CAN silenced, the
watchdog no longer fed; after a reset (QEMU's system_reset standing in for
the watchdog reset QEMU does not model) the record is read back and reported.

Usage: ecu_boot_test.py IMAGE.elf   (needs qemu-system-arm and arm-none-eabi-nm)
"""
import os
import re
import socket
import subprocess
import sys
import tempfile
import time

IMAGE = sys.argv[1] if len(sys.argv) > 1 else "build/ecu/ecu_stm32f407.elf"
NM = os.environ.get("ARM_NM", "arm-none-eabi-nm")
WALL_LIMIT_S = float(os.environ.get("ECU_BOOT_WALL_S", "60"))

results = []


def check(name, ok, why=""):
    results.append(ok)
    print(("PASS ecu_boot_%s" % name) if ok else ("FAIL ecu_boot_%s: %s" % (name, why)))
    sys.stdout.flush()


class Gdb:
    """A minimal client of the gdb remote serial protocol."""

    def __init__(self, path):
        deadline = time.time() + 10
        while True:
            try:
                self.s = socket.socket(socket.AF_UNIX)
                self.s.connect(path)
                break
            except OSError:
                self.s.close()
                if time.time() > deadline:
                    raise
                time.sleep(0.05)
        self.s.settimeout(WALL_LIMIT_S)
        self.buf = b""

    def _packet(self):
        while True:
            i = self.buf.find(b"$")
            j = self.buf.find(b"#", i) if i >= 0 else -1
            if i >= 0 and j >= 0 and len(self.buf) >= j + 3:
                data = self.buf[i + 1:j]
                self.buf = self.buf[j + 3:]
                self.s.sendall(b"+")
                return data.decode()
            chunk = self.s.recv(4096)
            if not chunk:
                raise EOFError("gdb stub closed the connection")
            self.buf += chunk

    def cmd(self, c):
        self.s.sendall(("$%s#%02x" % (c, sum(c.encode()) & 0xFF)).encode())
        return self._packet()

    def mem(self, addr, n):
        return bytes.fromhex(self.cmd("m%x,%x" % (addr, n)))

    def u32(self, addr):
        return int.from_bytes(self.mem(addr, 4), "little")

    def u8(self, addr):
        return self.mem(addr, 1)[0]

    def w32(self, addr, v):
        return self.cmd("M%x,4:%s" % (addr, (v & 0xFFFFFFFF).to_bytes(4, "little").hex()))

    def regs(self):
        g = self.cmd("g")
        return [int.from_bytes(bytes.fromhex(g[8 * i:8 * i + 8]), "little") for i in range(len(g) // 8)]

    def set_regs(self, r):
        return self.cmd("G" + "".join(v.to_bytes(4, "little").hex() for v in r))

    def cont(self):
        self.s.sendall(b"$c#63")

    def wait_stop(self):
        return self._packet()

    def halt(self):
        self.s.sendall(b"\x03")
        return self._packet()

    def kill(self):
        # "k" has no reply: the stub ends QEMU and closes the socket, so the close may
        # come before, during or after our ack of anything in flight (EPIPE, EOF).
        try:
            self.s.sendall(b"$k#6b")
        except OSError:
            pass

    def monitor(self, text):
        return self.cmd("qRcmd," + text.encode().hex())


def symbols(image):
    out = subprocess.run([NM, image], check=True, capture_output=True, text=True).stdout
    syms = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 3:
            syms[parts[2]] = int(parts[0], 16)
    return syms


# ecu_diag_block word offsets (targets/ecu/ecu_diag.h).
D = dict(magic=0, stage=1, periods=2, overruns=3, clock_status=4, core_hz=5, apb1_hz=6,
         wdg_configured=7, can_state=8, can_init_attempts=9, can_init_failures=10,
         can_busoff_recoveries=11, tx_failed=12, reset_flags=13, fault_before_reset=14,
         faults_total=15, last_fault_exception=16, last_fault_cfsr=17, last_fault_pc=18,
         stack_free_min=19, ecu_fault_periods=20)
# ecu_fault_record word offsets (targets/ecu/ecu_fault.h).
R = dict(magic=0, count=1, pending=2, exception=3, cfsr=4, hfsr=5, mmfar=6, bfar=7, pc=8,
         lr=9, xpsr=10, sp=11, exc_return=12, check=13)
ECU_DIAG_MAGIC = 0x45434431
ECU_FAULT_MAGIC = 0xFA017EC0
ECU_STAGE_LOOP = 5
ECU_CLK_E_HSE_TIMEOUT = 2
MS_BXCAN_DOWN = 0
TIM2 = 0x40000000
WDG_MIN_TIMEOUT_NS = 34_000_000      # ecu_wdg.h: /8, reload 199, LSI 47 kHz


def read_block(g, base, layout):
    raw = g.mem(base, 4 * len(layout))
    words = [int.from_bytes(raw[4 * i:4 * i + 4], "little") for i in range(len(layout))]
    return {k: words[i] for k, i in layout.items()}


def run_until(g, diag_addr, periods, wall_s):
    """Let the image run (at least once) until ecu_diag.periods >= periods or
    the wall limit; the image is halted on return."""
    deadline = time.time() + wall_s
    while True:
        g.cont()
        time.sleep(0.2)
        g.halt()
        d = read_block(g, diag_addr, D)
        if d["periods"] >= periods or time.time() > deadline:
            return d


def main():
    syms = symbols(IMAGE)
    need = ["ecu_diag", "ecu_noinit_record", "_sguard", "_sstack", "_estack", "_ehstack",
            "ecu_fault_capture", "ecu_vectors", "CAN1_TX_IRQHandler", "CAN1_RX0_IRQHandler",
            "CAN1_SCE_IRQHandler", "SysTick_Handler", "Reset_Handler", "MemManage_Handler"]
    missing = [n for n in need if n not in syms]
    if missing:
        check("image_symbols", False, "symbols missing from %s: %s" % (IMAGE, " ".join(missing)))
        return
    diag = syms["ecu_diag"]
    tmp = tempfile.mkdtemp(prefix="ecu_boot.")
    sock = os.path.join(tmp, "gdb.sock")
    log = os.path.join(tmp, "qemu.log")
    qemu = subprocess.Popen(
        ["qemu-system-arm", "-M", "netduinoplus2", "-nographic", "-monitor", "none",
         "-serial", "none", "-icount", "shift=0,sleep=off", "-d", "unimp,guest_errors",
         "-D", log, "-S", "-chardev", "socket,id=gdb0,path=%s,server=on,wait=off" % sock,
         "-gdb", "chardev:gdb0", "-kernel", IMAGE],
        stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        g = Gdb(sock)
        g.cmd("?")
        # TIM2 as a stopwatch of virtual time: QEMU clocks it at 1 GHz, and
        # with -icount shift=0 one instruction is 1 ns.
        g.w32(TIM2 + 0x28, 0)            # PSC
        g.w32(TIM2 + 0x2C, 0xFFFFFFFF)   # ARR
        g.w32(TIM2 + 0x14, 1)            # EGR.UG
        g.w32(TIM2 + 0x00, 1)            # CR1.CEN

        # 1. The first complete node period: a write watchpoint on ecu_diag.periods.
        # QEMU stops before the write: step over it with the watchpoint
        # removed, as gdb does.  (The start-up's .bss zeroing writes it too:
        # go on until it is 1.)
        wp = "%x,4" % (diag + 4 * D["periods"])
        stop, d = "", {"periods": 0, "magic": 0}
        for _ in range(64):
            g.cmd("Z2," + wp)
            g.cont()
            stop = g.wait_stop()
            g.cmd("z2," + wp)
            g.cmd("s")
            d = read_block(g, diag, D)
            if d["periods"] >= 1:
                break
        boot_ns = g.u32(TIM2 + 0x24)
        check("reaches_loop", "watch" in stop and d["periods"] == 1 and d["magic"] == ECU_DIAG_MAGIC,
              "stop reply %r, periods %d, diag magic 0x%08x" % (stop, d["periods"], d["magic"]))
        check("first_period_within_watchdog", 0 < boot_ns < WDG_MIN_TIMEOUT_NS,
              "first complete period %.3f ms of virtual time after reset (the watchdog's "
              "shortest timeout is 34 ms)" % (boot_ns / 1e6))
        print("# ecu_boot_first_period_ns=%d" % boot_ns)

        # 2. Let it run: ~400 periods with CAN absent.
        d1 = run_until(g, diag, 150, WALL_LIMIT_S)
        d2 = run_until(g, diag, 400, WALL_LIMIT_S)
        check("keeps_stepping", d2["periods"] >= 400 and d2["periods"] > d1["periods"],
              "periods %d then %d" % (d1["periods"], d2["periods"]))
        check("stage_loop", d2["stage"] == ECU_STAGE_LOOP, "stage %d" % d2["stage"])
        check("clock_hsi_fallback", d2["clock_status"] == ECU_CLK_E_HSE_TIMEOUT and
              d2["core_hz"] == 16_000_000 and d2["apb1_hz"] == 16_000_000,
              "clock status %d, core %d Hz, APB1 %d Hz (QEMU has no crystal: expected the HSE "
              "timeout and 16 MHz)" % (d2["clock_status"], d2["core_hz"], d2["apb1_hz"]))
        # The image is halted at an arbitrary instruction: inside a period,
        # ecu_fault_periods is already counted and periods not yet (ecu_main.c
        # counts the fault first), so the period in progress may show as +1.
        check("degraded_reported",
              d2["periods"] <= d2["ecu_fault_periods"] <= d2["periods"] + 1,
              "MS_FLT_ECU in %d of %d periods (on the HSI: every one, +1 for the period in progress)"
              % (d2["ecu_fault_periods"], d2["periods"]))
        check("watchdog_configured", d2["wdg_configured"] == 1, "wdg_configured %d" % d2["wdg_configured"])
        check("can_init_failure_reported",
              d2["can_state"] == MS_BXCAN_DOWN and d2["can_init_attempts"] >= 8 and
              d2["can_init_failures"] == d2["can_init_attempts"] and d2["tx_failed"] > 0,
              "CAN state %d, %d attempts, %d failures, %d frames refused"
              % (d2["can_state"], d2["can_init_attempts"], d2["can_init_failures"], d2["tx_failed"]))
        check("no_overrun", d2["overruns"] == 0, "%d overruns" % d2["overruns"])
        check("stack_margin", 512 <= d2["stack_free_min"] < syms["_estack"] - syms["_sstack"],
              "thread stack never used: %d bytes" % d2["stack_free_min"])
        print("# ecu_boot_stack_free_min_bytes=%d" % d2["stack_free_min"])

        # 3. Interrupt and fault configuration, read from the core.
        ipr = [g.u8(0xE000E400 + n) for n in (19, 20, 22)]
        systick = g.u8(0xE000ED23)
        shpr1 = [g.u8(0xE000ED18 + i) for i in range(3)]
        iser0 = g.u32(0xE000E100)
        check("nvic_priorities", ipr == [0x20, 0x10, 0x30] and systick == 0x20 and shpr1 == [0, 0, 0],
              "CAN1 TX/RX0/SCE 0x%02x/0x%02x/0x%02x, SysTick 0x%02x, faults %s"
              % (ipr[0], ipr[1], ipr[2], systick, shpr1))
        check("nvic_enables", iser0 & ((1 << 19) | (1 << 20) | (1 << 22)) == (1 << 19) | (1 << 20) | (1 << 22),
              "ISER0 0x%08x" % iser0)
        shcsr = g.u32(0xE000ED24)
        check("fault_exceptions_enabled", shcsr & (7 << 16) == 7 << 16, "SHCSR 0x%08x" % shcsr)
        g.w32(0xE000ED98, 0)
        mpu_ctrl, rbar, rasr = g.u32(0xE000ED94), g.u32(0xE000ED9C), g.u32(0xE000EDA0)
        check("mpu_stack_guard", mpu_ctrl == 5 and rbar & ~0x1F == syms["_sguard"] and
              rasr == (1 << 28) | (4 << 1) | 1,
              "MPU_CTRL 0x%x, region 0 base 0x%08x (guard 0x%08x), RASR 0x%08x"
              % (mpu_ctrl, rbar & ~0x1F, syms["_sguard"], rasr))
        vt = g.mem(syms["ecu_vectors"], 4 * 98)
        vec = [int.from_bytes(vt[4 * i:4 * i + 4], "little") for i in range(98)]
        irq_ok = all(v & 1 and v != 0 for v in vec[16:])
        check("vector_table", vec[0] == syms["_ehstack"] and vec[1] == syms["Reset_Handler"] | 1 and
              vec[16 + 19] == syms["CAN1_TX_IRQHandler"] | 1 and
              vec[16 + 20] == syms["CAN1_RX0_IRQHandler"] | 1 and
              vec[16 + 22] == syms["CAN1_SCE_IRQHandler"] | 1 and
              vec[15] == syms["SysTick_Handler"] | 1 and vec[4] == syms["MemManage_Handler"] | 1 and irq_ok,
              "16 + 82 entries expected, every interrupt slot a Thumb handler address")

        # 4. A thread-stack overflow, injected: SP into the MPU guard while in thread mode.
        for _ in range(50):
            r = g.regs()
            if r[16] & 0x1FF == 0:
                break
            g.cont()
            time.sleep(0.02)
            g.halt()
        periods_at_fault = g.u32(diag + 4 * D["periods"])
        r[13] = syms["_sguard"] + 16
        check("inject_stack_overflow", r[16] & 0x1FF == 0 and g.set_regs(r) == "OK",
              "could not halt in thread mode (xPSR 0x%08x)" % r[16])
        g.cont()
        time.sleep(0.5)
        g.halt()
        rec = read_block(g, syms["ecu_noinit_record"], R)
        pc = g.regs()[15]
        # MemManage (4), or HardFault (3) when the MemManage entry itself could
        # not stack: either way MSTKERR and a fault address in the guard.
        # (MMFAR is valid only for a data access, not for a stacking error.)
        in_guard = not rec["cfsr"] & 0x80 or syms["_sguard"] <= rec["mmfar"] < syms["_sguard"] + 32
        check("fault_recorded", rec["magic"] == ECU_FAULT_MAGIC and rec["pending"] == 1 and
              rec["exception"] in (3, 4) and rec["cfsr"] & 0x10 and in_guard and rec["count"] == 1,
              "record: magic 0x%08x pending %d exception %d CFSR 0x%08x MMFAR 0x%08x count %d"
              % (rec["magic"], rec["pending"], rec["exception"], rec["cfsr"], rec["mmfar"], rec["count"]))
        print("# ecu_boot_fault exception=%d cfsr=0x%08x hfsr=0x%08x mmfar=0x%08x"
              % (rec["exception"], rec["cfsr"], rec["hfsr"], rec["mmfar"]))
        g.cont()
        time.sleep(0.3)
        g.halt()
        periods_parked = g.u32(diag + 4 * D["periods"])
        in_capture = syms["ecu_fault_capture"] <= pc < syms["ecu_fault_capture"] + 0x200
        check("fault_parks_unfed", periods_parked == periods_at_fault and in_capture,
              "periods %d -> %d after the fault, PC 0x%08x (capture routine at 0x%08x)"
              % (periods_at_fault, periods_parked, pc, syms["ecu_fault_capture"]))

        # 5. The watchdog reset QEMU cannot model: system_reset (RAM is kept).
        g.monitor("system_reset")
        d3 = run_until(g, diag, 20, WALL_LIMIT_S)
        rec2 = read_block(g, syms["ecu_noinit_record"], R)
        check("fault_reported_after_reset",
              d3["periods"] >= 20 and d3["fault_before_reset"] == 1 and
              d3["last_fault_exception"] == rec["exception"] and d3["last_fault_cfsr"] & 0x10 and
              d3["faults_total"] == 1 and rec2["pending"] == 0 and d3["ecu_fault_periods"] >= 1,
              "after reset: periods %d, fault_before_reset %d, exception %d, CFSR 0x%08x, total %d, "
              "record pending %d" % (d3["periods"], d3["fault_before_reset"],
                                     d3["last_fault_exception"], d3["last_fault_cfsr"],
                                     d3["faults_total"], rec2["pending"]))
        g.kill()
    except (OSError, EOFError, socket.timeout) as e:
        check("gdb_session", False, "%s: %s" % (type(e).__name__, e))
    finally:
        try:
            qemu.wait(timeout=10)
        except subprocess.TimeoutExpired:
            qemu.kill()
            qemu.wait()
    check_log(log, d2 if "d2" in locals() else None)


def check_log(path, d2):
    try:
        lines = open(path).read().splitlines()
    except OSError as e:
        check("qemu_log", False, str(e))
        return
    w = re.compile(r"^([A-Za-z0-9 ]+): unimplemented device write \(size 4, offset 0x([0-9a-f]+), "
                   r"value 0x([0-9a-f]+)\)")
    writes = []
    for line in lines:
        m = w.match(line)
        if m:
            writes.append((m.group(1), int(m.group(2), 16), int(m.group(3), 16)))
    errors = [ln for ln in lines if "unimplemented device" not in ln and ln.strip()]
    check("no_guest_errors", not errors, "QEMU logged: %s" % " | ".join(errors[:3]))

    def is_wdg(x, off=None, val=None):   # QEMU 7.2 names the region at 0x40003000 "I2S2ext"
        return x[0] in ("IWDG", "I2S2ext") and (off is None or x[1] == off) and (val is None or x[2] == val)

    boots = [i for i, x in enumerate(writes) if is_wdg(x, 0, 0xCCCC)]
    check("watchdog_started_twice", len(boots) == 2, "%d watchdog starts in the log (boot, reset)" % len(boots))
    if len(boots) != 2:
        return
    first = writes[boots[0]:boots[1]]
    wdg_cfg = [(x[1], x[2]) for x in first[:6] if is_wdg(x)]
    check("watchdog_sequence", wdg_cfg[:5] == [(0, 0xCCCC), (0, 0x5555), (4, 1), (8, 199), (0, 0xAAAA)],
          "first IWDG writes %s" % wdg_cfg[:5])
    feeds = sum(1 for x in first if is_wdg(x, 0, 0xAAAA))
    check("watchdog_fed_per_period", d2 is not None and feeds >= d2["periods"] + 1,
          "%d feeds before the fault, %s periods seen at the last sample"
          % (feeds, d2["periods"] if d2 else "?"))
    flash = [x for x in first if x[0] == "Flash Int"]
    rcc_cr = [x[2] for x in first if x[0] == "RCC" and x[1] == 0]
    rcc_cfgr = [x[2] for x in first if x[0] == "RCC" and x[1] == 8]
    check("clock_tree_writes",
          bool(flash) and flash[0][1] == 0 and flash[0][2] & 0x700 == 0x700 and
          any(v & (1 << 16) for v in rcc_cr) and not (rcc_cr[-1] & (1 << 16)) and
          all(v & 3 != 2 for v in rcc_cfgr),
          "flash interface %s, RCC_CR writes %s, RCC_CFGR writes %s (expected: caches on, HSEON, "
          "HSEON off after the timeout, never SW = PLL)"
          % ([hex(x[2]) for x in flash], [hex(v) for v in rcc_cr], [hex(v) for v in rcc_cfgr]))
    # CAN init attempts (writes of MCR.INRQ) between watchdog feeds: the retry back-off.
    last_feed = max(i for i, x in enumerate(first) if is_wdg(x, 0, 0xAAAA))
    attempts, gap, gaps, in_attempt = 0, 0, [], False
    for x in first[:last_feed + 1]:
        if x[0] == "CAN1" and x[1] == 0 and x[2] & 1:
            if not in_attempt:
                attempts += 1
                if attempts > 1:
                    gaps.append(gap)
                gap = 0
            in_attempt = True
        elif is_wdg(x, 0, 0xAAAA):
            gap += 1
            in_attempt = False
    doubling = all(b >= a for a, b in zip(gaps, gaps[1:])) and bool(gaps) and gaps[0] <= 2 and \
        128 <= max(gaps) <= 130 and gaps[-1] == max(gaps)
    check("can_init_retried_with_backoff", attempts >= 8 and doubling,
          "%d attempts, periods between them %s (expected doubling from 1 to a cap of 128)"
          % (attempts, gaps))
    # The fault: CAN controller into init mode and TX pin recessive, then no feed.
    fault_tail = first[last_feed + 1:]
    silenced = any(x[0] == "CAN1" and x[1] == 0 and x[2] & 1 for x in fault_tail) and \
        any(x[0] == "GPIOB" and x[1] == 0x18 and x[2] == 1 << 9 for x in fault_tail)
    check("fault_silences_can", silenced and all(not is_wdg(x) for x in first[last_feed + 1:]),
          "last writes before the reset: %s" % fault_tail)


if __name__ == "__main__":
    main()
    sys.exit(0 if all(results) else 1)
