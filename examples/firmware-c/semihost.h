/* Arm semihosting (bkpt 0xAB), the two calls the firmware needs. */
#ifndef SEMIHOST_H
#define SEMIHOST_H

/** Writes a NUL-terminated string to the host's console (SYS_WRITE0). */
void semihost_print(const char *text);

/** Ends the program (SYS_EXIT): QEMU exits with status 0 if `success`, 1 otherwise. */
_Noreturn void semihost_exit(int success);

#endif
