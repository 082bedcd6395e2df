/* ecu_semihost.c - semihosting calls (ARM "Semihosting for AArch32 and AArch64", v2).
 *
 * A call is `bkpt 0xAB` (Thumb) with the operation in r0 and a pointer to its
 * argument in r1; the debugger/emulator returns a result in r0.
 */
#include "ecu_semihost.h"

#include <stdint.h>

#define SYS_WRITE0         0x04u
#define SYS_EXIT_EXTENDED  0x20u     /* SYS_EXIT with a parameter block: carries the status */
#define ADP_STOPPED_APPLICATION_EXIT 0x20026u

static uintptr_t semihost_call(uintptr_t op, const void *arg)
{
    register uintptr_t r0 __asm("r0") = op;
    register const void *r1 __asm("r1") = arg;
    /* "memory": the host reads the buffer r1 points to. */
    __asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

void ecu_semihost_write0(const char *s)
{
    (void)semihost_call(SYS_WRITE0, s);
}

void ecu_semihost_exit(int status)
{
    /* Plain SYS_EXIT on AArch32 can only say "success" or "failure";
     * the extended form passes the status through to QEMU's exit code. */
    const uint32_t block[2] = { ADP_STOPPED_APPLICATION_EXIT, (uint32_t)status };
    (void)semihost_call(SYS_EXIT_EXTENDED, block);
    for (;;) {
        /* The host did not stop us (no semihosting host): stay here. */
    }
}
