/* Linker script of the flight image (uav_image.c) on QEMU's mps2-an386.
 * Code at 0x00000000 (vector table first), RAM at 0x20000000: .data,
 * .bss, then .noinit (kept across a reset: neither loaded nor cleared),
 * then the stack at the top. No heap. */
MEMORY
{
    FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

ENTRY(uav_reset)
__stack_size = 16K;

SECTIONS
{
    .vectors : { KEEP(*(.vectors)) } > FLASH
    .text : {
        *(.text*)
        *(.rodata*)
        . = ALIGN(4);
    } > FLASH
    .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH
    __etext = .;
    .data : AT(__etext) {
        __data_start__ = .;
        *(.data*)
        . = ALIGN(4);
        __data_end__ = .;
    } > RAM
    .bss (NOLOAD) : {
        __bss_start__ = .;
        *(.bss*) *(COMMON)
        . = ALIGN(8);
        __bss_end__ = .;
    } > RAM
    .noinit (NOLOAD) : {
        *(.noinit*)
        . = ALIGN(8);
    } > RAM
    __stack = ORIGIN(RAM) + LENGTH(RAM);
    __StackLimit = __stack - __stack_size;
    ASSERT(. <= __StackLimit, "RAM overflow: .bss meets the stack")
}
