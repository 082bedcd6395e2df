/* ecu_sections.ld - section layout shared by every ECU image.
 *
 * Included by a memory file (mem_*.ld) that defines the FLASH and RAM regions
 * and ECU_STACK_SIZE.  Code and constants stay in FLASH; .data is linked in RAM
 * with its initial values stored in FLASH (copied by Reset_Handler); .bss is
 * zeroed; the main stack sits at the bottom of RAM (_estack is its top).  No heap
 * (no malloc in the images; the symbol check enforces it), so no `end`/`__end__`.
 */
ENTRY(Reset_Handler)

SECTIONS
{
    .text :
    {
        KEEP(*(.isr_vector))   /* must be first: the core reads SP and PC from here */
        *(.text .text.*)
        *(.rodata .rodata.*)
        . = ALIGN(4);
    } > FLASH

    /* Unwind tables of libgcc helpers, if any are linked (none with -fno-exceptions C). */
    .ARM.exidx :
    {
        *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    } > FLASH

    /* The main stack at the bottom of RAM, below .data/.bss: an overflow runs
     * off the start of RAM and faults instead of silently corrupting the
     * node's state.  Its own section, so arm-none-eabi-size counts it and the
     * link fails if stack + data + bss do not fit. */
    .stack (NOLOAD) :
    {
        . = ALIGN(8);
        _sstack = .;
        . = . + ECU_STACK_SIZE;
        . = ALIGN(8);
        _estack = .;
    } > RAM

    .data :
    {
        . = ALIGN(4);
        _sdata = .;
        *(.data .data.*)
        . = ALIGN(4);
        _edata = .;
    } > RAM AT > FLASH
    _sidata = LOADADDR(.data);

    .bss (NOLOAD) :
    {
        . = ALIGN(4);
        _sbss = .;
        *(.bss .bss.* COMMON)
        . = ALIGN(4);
        _ebss = .;
    } > RAM

    /DISCARD/ : { *(.comment) *(.ARM.attributes.discard) }
}
