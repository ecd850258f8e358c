/* mps2_an386.ld - memory map of the Arm MPS2 board with the AN386 FPGA image
 * (Cortex-M4), as QEMU's mps2-an386 machine models it: 4 MB of SSRAM1 at
 * 0x00000000 (code, from which the core boots: vector table first) and 4 MB of
 * SSRAM2/3 at 0x20000000 (data, bss, stack). Only for the on-target test
 * image (tests/CMakeLists.txt, firmware_qemu). */
ENTRY(reset_handler)
MEMORY {
  CODE (rx) : ORIGIN = 0x00000000, LENGTH = 4M
  RAM (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
SECTIONS {
  .text : {
    KEEP(*(.vectors))
    *(.text*)
    *(.rodata*)
    . = ALIGN(4);
  } > CODE
  .data : {
    __data_start = .;
    *(.data*)
    . = ALIGN(4);
    __data_end = .;
  } > RAM AT > CODE
  __data_load = LOADADDR(.data);
  .bss (NOLOAD) : {
    __bss_start = .;
    *(.bss*)
    *(COMMON)
    . = ALIGN(4);
    __bss_end = .;
  } > RAM
  __stack_top = ORIGIN(RAM) + LENGTH(RAM);
}
