/* ecu_startup.h - what the start-up code (ecu_startup.c) expects from the image.
 *
 * The vector table uses the STM32F4 interrupt numbers for the CAN controller
 * (CAN1 TX = 19, RX0 = 20, RX1 = 21, SCE = 22); every other slot points to the
 * default handler.  On the emulated MPS2 boards those interrupts never fire,
 * the slots are simply unused.
 */
#ifndef ECU_STARTUP_H
#define ECU_STARTUP_H

#include <stdint.h>

#define ECU_IRQ_CAN1_TX  19u
#define ECU_IRQ_CAN1_RX0 20u
#define ECU_IRQ_CAN1_RX1 21u
#define ECU_IRQ_CAN1_SCE 22u

/* Called by the default handler for any unexpected exception (number from IPSR:
 * 3 HardFault, 4 MemManage, 5 BusFault, 6 UsageFault, 16+n IRQ n).  Weak: the
 * default parks the core (a watchdog resets it); the golden image reports and exits. */
void ecu_fault_hook(uint32_t exception);

/* The application entry point, called after .data/.bss set-up (and FPU enable). */
int main(void);

#endif
