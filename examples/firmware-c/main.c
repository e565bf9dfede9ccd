/* zmp's momentum controller on a Cortex-M4F, from C.
 *
 * The C API of zmp-ffi (include/zmp.h, libzmp_ffi.a for thumbv7em-none-eabihf) runs the
 * recorded tick vectors (vectors.h, the sequence of examples/firmware-m4), compares every
 * output with the host's f32 result bit for bit (check.c, the same code as the host C
 * test), prints PASS or FAIL over semihosting and exits with that status. Under QEMU with
 * `-icount shift=3` it also counts the instructions of a tick with SysTick, by the method
 * of examples/firmware-m4: after checking the count against a calibration loop, the ticks
 * are timed and the same loop without the tick (its overhead) is subtracted.
 *
 * `make run` from this directory (needs arm-none-eabi-gcc and qemu-system-arm). */
#include <stdint.h>
#include "check.h"
#include "semihost.h"
#include "zmp.h"

/* The `-icount shift` QEMU runs with: each instruction advances the clock by 2^S ns. */
#define ICOUNT_SHIFT 3
/* SysTick on the processor clock of mps2-an386, 25 MHz: 40 ns per count. */
#define NS_PER_COUNT 40

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)

/* The controller: static, no heap. */
static zmp_controller ctl;

/* Keeps the compiler from dropping or hoisting work on `p`. */
#define BLACK_BOX(p) __asm__ volatile("" : : "r"(p) : "memory")

static void print(const char *text) { semihost_print(text); }

static void print_u(uint32_t v) {
    char buf[11];
    semihost_print(zmp_check_utoa(v, buf));
}

static uint32_t now(void) { return SYST_CVR; }

/* SysTick counts between two readings (the counter runs down from 2^24 - 1). */
static uint32_t elapsed(uint32_t start, uint32_t end) { return (start - end) & 0x00FFFFFFu; }

/* `n` iterations of `subs; bne`, 2 instructions each; one call site for both runs. */
__attribute__((noinline)) static void spin(uint32_t n) {
    __asm__ volatile("1: subs %0, %0, #1\n bne 1b" : "+r"(n) : : "cc");
}

static uint32_t instructions(uint32_t counts) { return (counts * NS_PER_COUNT) >> ICOUNT_SHIFT; }

/* The unit measured: one tick through the C API. */
__attribute__((noinline)) static void tick(const zmp_input *in, zmp_output *out) {
    zmp_controller_tick(&ctl, in, out);
}

/* Times ticks [from, to) of the vectors and prints the net instructions per tick. */
static void timed(const char *what, uint32_t from, uint32_t to) {
    zmp_output out;
    uint32_t t0 = now();
    for (uint32_t k = from; k < to; k++) {
        zmp_input in = zmp_check_input(k);
        BLACK_BOX(&in);
        tick(&in, &out);
        BLACK_BOX(&out);
    }
    uint32_t t1 = now();
    for (uint32_t k = from; k < to; k++) {
        zmp_input in = zmp_check_input(k);
        BLACK_BOX(&in);
        BLACK_BOX(&out);
    }
    uint32_t t2 = now();
    uint32_t n = to - from;
    uint32_t gross = instructions(elapsed(t0, t1)), overhead = instructions(elapsed(t1, t2));
    uint32_t net = gross > overhead ? gross - overhead : 0;
    print_u(n);
    print(" ");
    print(what);
    print(" ticks: ");
    print_u(gross);
    print(" instructions (");
    print_u(overhead);
    print(" loop overhead): ");
    print_u(net / n);
    print(".");
    uint32_t cents = (net % n) * 100 / n;
    if (cents < 10) print("0");
    print_u(cents);
    print(" per tick\n");
}

int main(void) {
    SYST_RVR = 0x00FFFFFFu;
    SYST_CVR = 0;
    SYST_CSR = 0x5; /* processor clock, no interrupt, enabled */

    /* Calibration: spin(220000) runs exactly 400000 instructions more than spin(20000).
     * One SysTick count is 40 / 2^S instructions and each reading is quantised to it, so the
     * difference may be off by two counts. */
    uint32_t t0 = now();
    spin(20000);
    uint32_t t1 = now();
    spin(220000);
    uint32_t t2 = now();
    uint32_t counts = elapsed(t1, t2) - elapsed(t0, t1);
    uint32_t calibration = instructions(counts);
    uint32_t off = calibration > 400000 ? calibration - 400000 : 400000 - calibration;
    int calibrated = off <= ((2 * NS_PER_COUNT) >> ICOUNT_SHIFT) + 1;
    print("calibration: 400000 instructions -> ");
    print_u(counts);
    print(" SysTick counts -> ");
    print_u(calibration);
    print(calibrated ? " instructions (exact to one count)\n"
                     : " instructions (NOT exact: the counts below are not instructions; "
                       "run under qemu -icount shift=3)\n");
    print("controller state: ZMP_CONTROLLER_SIZE = ");
    print_u(ZMP_CONTROLLER_SIZE);
    print(" bytes (static)\n");

    /* Timed pass (closed loop, then the special paths), from a fresh controller. */
    zmp_model model;
    zmp_config config;
    zmp_check_setup(&model, &config);
    int32_t err = zmp_controller_init(&ctl, &model, &config);
    if (err != ZMP_OK) {
        print("FAIL: ");
        print(zmp_error_str(err));
        print("\n");
        return 1;
    }
    timed("closed-loop", 0, zmp_check_closed_loop_ticks());
    timed("special-path", zmp_check_closed_loop_ticks(), zmp_check_ticks());

    /* Checked pass: check.c initialises its own controllers. */
    uint32_t failed = zmp_check_all(print);
    print(failed ? "FAIL\n" : "PASS\n");
    return failed ? 1 : 0;
}
