/* Reset and the vector table for the Cortex-M4F of QEMU's mps2-an386: the FPU on, .data
 * copied from flash, .bss zeroed, then main(). A fault prints FAIL and exits with failure
 * (the panic handler of zmp-ffi, unreachable, would end in one). */
#include <stdint.h>
#include "semihost.h"

extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;
int main(void);

_Noreturn void Reset_Handler(void) {
    /* CPACR: full access to CP10 and CP11 (the FPU) before any float instruction. */
    *(volatile uint32_t *)0xE000ED88u |= 0xFu << 20;
    __asm__ volatile("dsb\n isb" ::: "memory");
    for (uint32_t *src = &_sidata, *dst = &_sdata; dst < &_edata;) *dst++ = *src++;
    for (uint32_t *dst = &_sbss; dst < &_ebss;) *dst++ = 0;
    semihost_exit(main() == 0);
}

_Noreturn void Fault_Handler(void) {
    semihost_print("FAIL: processor fault (HardFault or another exception)\n");
    semihost_exit(0);
}

__attribute__((section(".vectors"), used))
const void *const vector_table[16] = {
    &_estack, Reset_Handler, Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler,
    Fault_Handler, 0, 0, 0, 0, Fault_Handler, Fault_Handler, 0, Fault_Handler, Fault_Handler,
};
