/* ecu_main.c - the production ECU image: start-up, then one steering-node
 * period per SysTick period.
 *
 * Start-up, in this order (docs/ecu.md): read back the reset cause and the
 * fault record of the previous run; start the independent watchdog (from
 * here every later wait is covered by it); the clock tree (HSE + PLL to
 * 168 MHz, or the HSI fallback); fault handling (MPU guard, fault
 * exceptions); interrupt priorities; the node; the SysTick period; CAN (a
 * failed init is retried by the driver with a back-off).  Every wait of the
 * start-up is bounded in time.
 *
 * The loop: the SysTick handler only counts periods; the loop sleeps until
 * the count changes (interrupts masked across the check and the wfi: no lost
 * wake-up), services the CAN controller (TX timeouts, error state, init
 * retries, bus-off recovery), runs ecu_app_period() (received frames into
 * the node, exactly one ms_steer_step(), the produced frames out) and, the
 * period complete, feeds the watchdog.  Integer only; no malloc, no
 * semihosting, no stdio.
 */
#include <stdint.h>

#include "bxcan/ms_bxcan.h"
#include "ecu_app.h"
#include "ecu_board.h"
#include "ecu_clock.h"
#include "ecu_cm.h"
#include "ecu_config.h"
#include "ecu_diag.h"
#include "ecu_fault.h"
#include "ecu_stm32f4.h"
#include "ecu_tick.h"
#include "ecu_wdg.h"
#include "ms_config.h"
#include "ms_hal.h"
#include "ms_node.h"
#include "ms_proto.h"
#include "ms_steer.h"

/* Watchdog: /8, reload 199: 34 ms (LSI 47 kHz) .. 94 ms (17 kHz), ecu_wdg.h. */
#define WDG_RELOAD 199u
#define STACK_CHECK_PERIODS 100u     /* the high-water scan once a second */
#define STACK_MARGIN_BYTES 512u      /* less untouched thread stack than this: degraded */

/* Caller-owned state of the node (about 1 KiB): static, not on the stack. */
static ecu_app app;
volatile ecu_diag_block ecu_diag;

int main(void)
{
    ecu_diag.magic = ECU_DIAG_MAGIC;
    ecu_diag.stage = ECU_STAGE_RESET;
    ecu_boot_info boot;
    ecu_fault_boot(&boot);
    ecu_diag.reset_flags = boot.reset_flags;
    ecu_diag.fault_before_reset = boot.fault_before_reset ? 1u : 0u;
    ecu_diag.faults_total = boot.faults_total;
    ecu_diag.last_fault_exception = boot.last.exception;
    ecu_diag.last_fault_cfsr = boot.last.cfsr;
    ecu_diag.last_fault_pc = boot.last.pc;

    /* Out of reset the core runs on the HSI: SysTick times the start-up. */
    ecu_tick_stopwatch_start(ECU_HSI_HZ);
    ecu_diag.wdg_configured = ecu_wdg_start(ECU_WDG_PR_DIV8, WDG_RELOAD, 2000u,
                                            ecu_tick_stopwatch_us, 0) ? 1u : 0u;
    ecu_diag.stage = ECU_STAGE_WATCHDOG;

    const ecu_clock_cfg ccfg = { ECU_HSE_HZ, 10000u, 2000u, 1000u, ecu_tick_stopwatch_us, 0 };
    ecu_clock clk;
    ecu_clock_init(&ccfg, &clk);
    ecu_diag.clock_status = (uint32_t)clk.status;
    ecu_diag.core_hz = clk.core_hz;
    ecu_diag.apb1_hz = clk.apb1_hz;
    ecu_diag.stage = ECU_STAGE_CLOCK;

    ecu_fault_init();
    ecu_board_priorities();

    const ms_steer_params *par = ecu_config_params();   /* with the strategy of the build (ECU_STRATEGY) */
    if (ecu_app_init(&app, ecu_config_steer(), par, ecu_config_node()) != MS_NODE_OK)
        return 1;   /* the built-in configuration is checked by the host tests */
    if (!ecu_tick_start(clk.core_hz, par->step_us))
        return 2;   /* returning parks the core: the watchdog resets it */
    ecu_diag.stage = ECU_STAGE_TICK;

    ms_hal hal;
    /* A command frame not on the bus within one period is stale: abort it. */
    const ms_hal_status can_st = ecu_board_init(&hal, clk.apb1_hz, par->step_us);
    const bool have_can = can_st != MS_HAL_EINVAL;   /* EIO: down for now, retried */
    if (have_can) {
        const uint32_t rx_ids[2] = { MS_ID_DEMAND, MS_ID_SPEED };
        (void)ms_hal_can_set_filters(&hal, rx_ids, 2);
    }
    ecu_diag.stage = ECU_STAGE_CAN;
    ecu_enable_irqs();

    /* Restarted by the watchdog or after a fault: say so on the bus until a
     * status frame has been handed to the controller. */
    bool restart_unreported = boot.fault_before_reset ||
                              (boot.reset_flags & (ECU_RCC_CSR_IWDGRSTF | ECU_RCC_CSR_WWDGRSTF)) != 0u;
    bool stack_low = false;
    ecu_diag.stack_free_min = ecu_stack_free_bytes();
    uint32_t seen = ecu_tick_count();
    for (;;) {
        const uint32_t now_tick = ecu_tick_wait_next(seen);
        const uint32_t elapsed = now_tick - seen;
        seen = now_tick;
        ms_bxcan *can = ecu_board_can();
        if (have_can)
            ms_bxcan_poll(can);
        const bool degraded = restart_unreported || clk.status != ECU_CLK_OK || stack_low;
        if (degraded) {
            ms_node_note_ecu_fault(&app.node);
            ecu_diag.ecu_fault_periods++;
        }
        const uint64_t failed_before = app.tx_failed;
        /* Without CAN the node still steps: no demand arrives, the core's
         * supervision holds the safe state, and TX failures are counted. */
        (void)ecu_app_period(&app, have_can ? &hal : NULL, ecu_tick_now_us(), elapsed,
                             ECU_CAN_RX_RING);
        if (restart_unreported && app.tx_failed == failed_before)
            restart_unreported = false;   /* this period's status frame went to the controller */

        ecu_diag.periods++;
        if (elapsed > 1u)
            ecu_diag.overruns++;
        if (ecu_diag.periods % STACK_CHECK_PERIODS == 0u) {
            const uint32_t free_b = ecu_stack_free_bytes();
            if (free_b < ecu_diag.stack_free_min)
                ecu_diag.stack_free_min = free_b;
            stack_low = free_b < STACK_MARGIN_BYTES;
        }
        ecu_diag.can_state = (uint32_t)ms_bxcan_link_state(can);
        ecu_diag.can_init_attempts = can->stats.init_attempts;
        ecu_diag.can_init_failures = can->stats.init_failures;
        ecu_diag.can_busoff_recoveries = can->stats.busoff_recoveries;
        ecu_diag.tx_failed = (uint32_t)app.tx_failed;   /* the low word: wraps as every diag counter */
        ecu_diag.stage = ECU_STAGE_LOOP;
        /* The period is complete: only now the watchdog is fed. */
        ecu_wdg_feed();
    }
}
