/* ecu_startup.c - reset handler and vector table for Cortex-M3/M4F/M0+ images.
 *
 * Written in C (no assembly file): on ARMv7-M/ARMv6-M the hardware stacks the
 * caller-saved registers on exception entry, so ordinary C functions are valid
 * handlers, and the core loads SP from word 0 of the table before Reset_Handler
 * runs.  Symbols (_sidata, _sdata, ...) come from ecu_sections.ld.
 */
#include <stdint.h>

#include "ecu_cm.h"
#include "ecu_startup.h"

extern uint32_t _sidata[], _sdata[], _edata[], _sbss[], _ebss[], _estack[];

void Reset_Handler(void);
void ecu_default_handler(void);

void NMI_Handler(void) __attribute__((weak, alias("ecu_default_handler")));
void HardFault_Handler(void) __attribute__((weak, alias("ecu_default_handler")));
void MemManage_Handler(void) __attribute__((weak, alias("ecu_default_handler")));
void BusFault_Handler(void) __attribute__((weak, alias("ecu_default_handler")));
void UsageFault_Handler(void) __attribute__((weak, alias("ecu_default_handler")));
void SVC_Handler(void) __attribute__((weak, alias("ecu_default_handler")));
void DebugMon_Handler(void) __attribute__((weak, alias("ecu_default_handler")));
void PendSV_Handler(void) __attribute__((weak, alias("ecu_default_handler")));
void SysTick_Handler(void) __attribute__((weak, alias("ecu_default_handler")));
void CAN1_TX_IRQHandler(void) __attribute__((weak, alias("ecu_default_handler")));
void CAN1_RX0_IRQHandler(void) __attribute__((weak, alias("ecu_default_handler")));
void CAN1_RX1_IRQHandler(void) __attribute__((weak, alias("ecu_default_handler")));
void CAN1_SCE_IRQHandler(void) __attribute__((weak, alias("ecu_default_handler")));

/* Word 0 is a data pointer (the initial SP), the rest are code pointers; a
 * union keeps that ISO C (no object-to-function pointer cast). */
typedef union {
    void (*handler)(void);
    const void *stack_top;
} ecu_vector;

#define ECU_N_IRQ 32u

__attribute__((section(".isr_vector"), used))
const ecu_vector ecu_vectors[16u + ECU_N_IRQ] = {
    [0] = { .stack_top = _estack },
    [1] = { .handler = Reset_Handler },
    [2] = { .handler = NMI_Handler },
    [3] = { .handler = HardFault_Handler },
    [4] = { .handler = MemManage_Handler },
    [5] = { .handler = BusFault_Handler },
    [6] = { .handler = UsageFault_Handler },
    [7] = { .handler = 0 }, [8] = { .handler = 0 },      /* reserved */
    [9] = { .handler = 0 }, [10] = { .handler = 0 },
    [11] = { .handler = SVC_Handler },
    [12] = { .handler = DebugMon_Handler },
    [13] = { .handler = 0 },                  /* reserved */
    [14] = { .handler = PendSV_Handler },
    [15] = { .handler = SysTick_Handler },
#define D_ { .handler = ecu_default_handler }
    /* IRQ 0..31 */
    D_, D_, D_, D_, D_, D_, D_, D_,
    D_, D_, D_, D_, D_, D_, D_, D_,
    D_, D_, D_,
    { .handler = CAN1_TX_IRQHandler },        /* 19 */
    { .handler = CAN1_RX0_IRQHandler },       /* 20 */
    { .handler = CAN1_RX1_IRQHandler },       /* 21 */
    { .handler = CAN1_SCE_IRQHandler },       /* 22 */
    D_,
    D_, D_, D_, D_, D_, D_, D_, D_,
#undef D_
};

__attribute__((weak)) void ecu_fault_hook(uint32_t exception)
{
    (void)exception;
    for (;;) {
        /* Parked: nothing sensible can run; the watchdog (if armed) resets us. */
    }
}

void ecu_default_handler(void)
{
    uint32_t ipsr;
    __asm volatile("mrs %0, ipsr" : "=r"(ipsr));
    ecu_fault_hook(ipsr & 0x1FFu);
    for (;;) {
    }
}

void Reset_Handler(void)
{
#if defined(__ARM_FP)
    /* Hard-float build: grant full access to CP10/CP11 before any FP
     * instruction can run (an FP instruction with the FPU off is a UsageFault). */
    ECU_SCB_CPACR |= 0xFu << 20;
    ecu_dsb_isb();
#endif
    /* .data: copy initial values from flash (LMA) to RAM (VMA); .bss: zero.
     * Sizes come from linker symbols of different "objects", so they are
     * computed as addresses, not by comparing pointers. */
    const uintptr_t data_words = ((uintptr_t)_edata - (uintptr_t)_sdata) / 4u;
    for (uintptr_t i = 0; i < data_words; ++i)
        _sdata[i] = _sidata[i];
    const uintptr_t bss_words = ((uintptr_t)_ebss - (uintptr_t)_sbss) / 4u;
    for (uintptr_t i = 0; i < bss_words; ++i)
        _sbss[i] = 0u;
    (void)main();
    for (;;)
        ecu_wfi();
}
