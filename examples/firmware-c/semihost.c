/* See semihost.h. */
#include "semihost.h"

static int semihost_call(int op, const void *arg) {
    register int r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

void semihost_print(const char *text) { semihost_call(0x04, text); /* SYS_WRITE0 */ }

_Noreturn void semihost_exit(int success) {
    /* ADP_Stopped_ApplicationExit, or ADP_Stopped_RunTimeErrorUnknown. */
    semihost_call(0x18, (const void *)(success ? 0x20026u : 0x20023u));
    for (;;) {}
}
