/* harness.h - output of the on-target test image (startup.c): semihosting. */
#ifndef PLUMB_FW_QEMU_HARNESS_H
#define PLUMB_FW_QEMU_HARNESS_H

void harness_write(const char* text);
void harness_exit(int code);

#endif
