/* SPDX-License-Identifier: BSD-3-Clause */
/* Linker script of the flight image (uav_image.c) on QEMU's mps2-an386.
 * Code at 0x00000000 (vector table first), RAM at 0x20000000: .data,
 * .bss, then the stack at the top. No heap. The persistent block (neither loaded nor
 * cleared, so a reset leaves it as it was) sits in the board's PSRAM at
 * 0x21000000, which is QEMU's machine memory: backed by a file
 * (-machine memory-backend=...), it also outlives the emulator process,
 * like a battery-backed RAM or an FRAM on a real board. */
MEMORY
{
    FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
    PSRAM (rw)  : ORIGIN = 0x21000000, LENGTH = 16M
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
    __ram_end = .;
    /* the persistent block: a symbol, not a section, so that no program
     * header covers it and the loader never zero-fills it on a reset */
    uav_persist = ORIGIN(PSRAM);
    __stack = ORIGIN(RAM) + LENGTH(RAM);
    __StackLimit = __stack - __stack_size;
    ASSERT(__ram_end <= __StackLimit, "RAM overflow: .bss meets the stack")
}
