/* The host C test of zmp-ffi: the checks of check.c compiled with the machine's cc and
 * linked with the host static library (libzmp_ffi.a of `cargo build -p zmp-ffi`).
 * `make host-test` builds and runs it; exit status 0 on PASS. */
#include <stdio.h>
#include "check.h"

static void print(const char *text) { fputs(text, stdout); }

int main(void) {
    uint32_t failed = zmp_check_all(print);
    puts(failed ? "FAIL" : "PASS");
    return failed ? 1 : 0;
}
