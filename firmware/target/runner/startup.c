/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Reset and fault handling for the test images on QEMU mps2-an386.
 *
 * Reset copies .data, enables the FPU (CPACR CP10/CP11 full access; without
 * it the first float instruction faults), then hands over to newlib's crt0
 * (_start), which clears .bss, sets up semihosting and calls main. A fault
 * prints its status registers over semihosting and exits with code 99 so a
 * crash never hangs the emulator.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

extern uint32_t __etext, __data_start__, __data_end__, __stack;
extern void _start(void);

void vigil_reset(void);
void vigil_fault(void);

void vigil_reset(void)
{
    const uint32_t *src = &__etext;
    for (uint32_t *dst = &__data_start__; dst < &__data_end__;) {
        *dst++ = *src++;
    }
    volatile uint32_t *cpacr = (volatile uint32_t *)0xE000ED88u;
    *cpacr |= 0xFu << 20;
    __asm volatile("dsb\n\tisb" ::: "memory");
    _start();
    for (;;) {
    }
}

void vigil_fault(void)
{
    volatile uint32_t *cfsr = (volatile uint32_t *)0xE000ED28u;
    volatile uint32_t *hfsr = (volatile uint32_t *)0xE000ED2Cu;
    volatile uint32_t *mmfar = (volatile uint32_t *)0xE000ED34u;
    volatile uint32_t *bfar = (volatile uint32_t *)0xE000ED38u;
    printf("\n*** FAULT: CFSR=0x%08lx HFSR=0x%08lx MMFAR=0x%08lx BFAR=0x%08lx\n",
           (unsigned long)*cfsr, (unsigned long)*hfsr, (unsigned long)*mmfar,
           (unsigned long)*bfar);
    exit(99);
}

typedef void (*vigil_vector)(void);

__attribute__((section(".vectors"), used))
static const vigil_vector vectors[16] = {
    (vigil_vector)(uintptr_t)&__stack, /* initial SP */
    vigil_reset,                       /* reset */
    vigil_fault,                       /* NMI */
    vigil_fault,                       /* HardFault */
    vigil_fault,                       /* MemManage */
    vigil_fault,                       /* BusFault */
    vigil_fault,                       /* UsageFault */
    0, 0, 0, 0,
    vigil_fault,                       /* SVCall */
    vigil_fault,                       /* DebugMon */
    0,
    vigil_fault,                       /* PendSV */
    vigil_fault,                       /* SysTick */
};
