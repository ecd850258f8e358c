/* startup.c - the smallest start-up of a Cortex-M4F for the on-target test
 * image (QEMU mps2-an386): the vector table (initial stack pointer, reset and
 * fault handlers), .data copied from flash, .bss zeroed, the FPU enabled
 * (CPACR: CP10 and CP11 full access, ARMv7-M ARM B3.2.20), then main. Output
 * and exit by Arm semihosting (the "Semihosting for AArch32 and AArch64"
 * specification: SYS_WRITE0 0x04, SYS_EXIT 0x18, trapped by BKPT 0xAB on
 * M-profile), hand-written because newlib's rdimon would pull stdio and a heap
 * into an image that exists to show the corrector needs neither. Test
 * harness only: the corrector (firmware/plumb_fw.c) has no I/O. */
#include <stdint.h>

#include "harness.h"

extern uint32_t __data_start, __data_end, __data_load, __bss_start, __bss_end, __stack_top;

int main(void);
void reset_handler(void);
void fault_handler(void);

static uint32_t semihost(uint32_t op, const void* arg) {
  register uint32_t r0 __asm__("r0") = op;
  register const void* r1 __asm__("r1") = arg;
  __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

void harness_write(const char* text) { (void)semihost(0x04u, text); }

void harness_exit(int code) {
  /* SYS_EXIT with ADP_Stopped_ApplicationExit (0x20026) or ADP_Stopped_RunTimeErrorUnknown (0x20023). */
  (void)semihost(0x18u, (const void*)(uintptr_t)(code == 0 ? 0x20026u : 0x20023u));
  for (;;) {
  }
}

void fault_handler(void) {
  harness_write("FAULT\n");
  harness_exit(1);
}

void reset_handler(void) {
  uint32_t* src = &__data_load;
  uint32_t* dst;
  for (dst = &__data_start; dst < &__data_end;) *dst++ = *src++;
  for (dst = &__bss_start; dst < &__bss_end;) *dst++ = 0u;
  *(volatile uint32_t*)0xE000ED88u |= 0xFu << 20; /* CPACR: CP10, CP11 */
  __asm__ volatile("dsb\n isb" ::: "memory");
  harness_exit(main());
}

__attribute__((section(".vectors"), used)) static void (*const vectors[16])(void) = {(void (*)(void))(&__stack_top),
                                                                                     reset_handler,
                                                                                     fault_handler,
                                                                                     fault_handler,
                                                                                     fault_handler,
                                                                                     fault_handler,
                                                                                     fault_handler};
