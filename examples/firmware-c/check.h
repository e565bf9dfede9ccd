/* The checks shared by the host C test (host_test.c) and the Cortex-M4F firmware (main.c):
 * the recorded tick vectors through the C API of zmp-ffi, compared bit for bit with the
 * host's Rust f32 outputs, plus init errors, the filter state and the uninitialised
 * controller from C. Freestanding: no libc, output through a callback. */
#ifndef ZMP_CHECK_H
#define ZMP_CHECK_H

#include <stdint.h>
#include "zmp.h"

/** Prints a NUL-terminated string (no newline added). */
typedef void (*zmp_check_print)(const char *text);

/** Runs every check, printing what it finds; returns the number of failed checks. */
uint32_t zmp_check_all(zmp_check_print print);

/** The input of tick `k` of the vectors (entries past ZMP_VEC_LINKS zero). */
zmp_input zmp_check_input(uint32_t k);

/** The model and configuration the vectors were recorded with (every addition on). */
void zmp_check_setup(zmp_model *model, zmp_config *config);

/** Ticks in the vectors, and of them the closed-loop ones at the start. */
uint32_t zmp_check_ticks(void);
uint32_t zmp_check_closed_loop_ticks(void);

/** Writes the decimal digits of `v` into `buf` (at least 11 bytes), NUL-terminated. */
char *zmp_check_utoa(uint32_t v, char *buf);

#endif
