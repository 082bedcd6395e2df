/* ecu_semihost.h - ARM semihosting output and exit, without newlib.
 *
 * Used by the golden-vector image only: under QEMU (-semihosting) or a debug
 * probe the host services `bkpt 0xAB`; on a board with no debugger attached
 * the same instruction faults, which is why the production image never links
 * this file.
 */
#ifndef ECU_SEMIHOST_H
#define ECU_SEMIHOST_H

/* Write a NUL-terminated string to the host's console (SYS_WRITE0). */
void ecu_semihost_write0(const char *s);

/* End the emulation with exit status `status` (SYS_EXIT_EXTENDED); never returns. */
void ecu_semihost_exit(int status) __attribute__((noreturn));

#endif
