/* ecu_tick.h - the fixed-period SysTick tick and the monotonic clock built on it.
 *
 * SysTick counts the core clock down from a reload value; each wrap is one
 * period and raises the SysTick exception, whose handler counts periods.  The
 * main loop waits for the count to change and runs one steering step per
 * period (ecu_main.c); it never steps from the handler, so a slow step delays
 * the next one instead of nesting.  Time between wraps is read from the
 * down-counter, so ecu_tick_now_us() has 1/core_MHz resolution.
 */
#ifndef ECU_TICK_H
#define ECU_TICK_H

#include <stdbool.h>
#include <stdint.h>

/* Start the tick: false when period_us * core_hz / 1e6 is not an integer in
 * 1..2^24 (SysTick's 24-bit reload) or core_hz is not a multiple of 1 MHz. */
bool ecu_tick_start(uint32_t core_hz, uint32_t period_us);

/* Periods elapsed since ecu_tick_start (wraps at 2^32 periods). */
uint32_t ecu_tick_count(void);

/* Microseconds since ecu_tick_start; monotonic for 2^64 periods.  Callable from
 * thread mode and from handlers that may block SysTick (a wrap pending but not
 * yet counted is accounted for). */
uint64_t ecu_tick_now_us(void);

/* The SysTick exception handler (placed in the vector table by name). */
void SysTick_Handler(void);

#endif
