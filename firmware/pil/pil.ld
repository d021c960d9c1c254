/* Memory map of QEMU's mps2-an500 (ARM MPS2 with the AN500 FPGA image, a Cortex-M7): 4 MB of
 * ZBT SSRAM at 0 (code, the vector table at reset) and 4 MB at 0x20000000 (data, stack). */
MEMORY
{
  SSRAM1 (rwx) : ORIGIN = 0x00000000, LENGTH = 4M
  SSRAM2 (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

ENTRY(Reset_Handler)

SECTIONS
{
  .text : {
    KEEP(*(.vectors))
    *(.text*)
    *(.rodata*)
    . = ALIGN(4);
    __init_array_start = .;
    KEEP(*(.init_array*))
    __init_array_end = .;
  } > SSRAM1

  .ARM.exidx : { *(.ARM.exidx*) } > SSRAM1

  .data : {
    . = ALIGN(4);
    __data_start = .;
    *(.data*)
    . = ALIGN(4);
    __data_end = .;
  } > SSRAM2 AT > SSRAM1
  __data_load = LOADADDR(.data);

  .bss (NOLOAD) : {
    . = ALIGN(4);
    __bss_start = .;
    *(.bss*)
    *(COMMON)
    . = ALIGN(4);
    __bss_end = .;
  } > SSRAM2

  __stack_top = ORIGIN(SSRAM2) + LENGTH(SSRAM2);
}
