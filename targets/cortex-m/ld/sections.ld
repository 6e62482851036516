/* Section layout shared by every Cortex-M program. The including script
   defines the FLASH and RAM regions and __stack_size; the stack is the top
   __stack_size bytes of RAM, and the link fails if .data + .bss (+ heap
   reserve) do not fit below it. */
ENTRY(rprime_reset_handler)

SECTIONS
{
  .text :
  {
    __vectors_start = .;
    LONG(__stack_top)
    KEEP(*(.rprime_vectors))
    *(.text .text.*)
    *(.rodata .rodata.*)
    KEEP(*(.eh_frame))
    . = ALIGN(4);
    __text_end = .;
  } > FLASH

  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
  .ARM.exidx :
  {
    __exidx_start = .;
    *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    __exidx_end = .;
  } > FLASH

  .init_array :
  {
    . = ALIGN(4);
    __preinit_array_start = .;
    KEEP(*(.preinit_array))
    __preinit_array_end = .;
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
    __fini_array_start = .;
    KEEP(*(SORT(.fini_array.*)))
    KEEP(*(.fini_array))
    __fini_array_end = .;
  } > FLASH

  .data :
  {
    . = ALIGN(4);
    __data_start = .;
    *(.data .data.*)
    . = ALIGN(4);
    __data_end = .;
  } > RAM AT > FLASH
  __data_load = LOADADDR(.data);

  .bss (NOLOAD) :
  {
    . = ALIGN(4);
    __bss_start = .;
    *(.bss .bss.* COMMON)
    . = ALIGN(4);
    __bss_end = .;
  } > RAM

  /* Neither loaded nor zeroed by the reset handler: survives a system reset
     (e.g. the firmware's reset record, firmware/board.hpp). Undefined after
     power-up: its users check their own magic word. */
  .noinit (NOLOAD) :
  {
    . = ALIGN(4);
    *(.noinit .noinit.*)
    . = ALIGN(4);
  } > RAM

  . = ALIGN(8);
  end = .;
  __end__ = .;

  __stack_top = ORIGIN(RAM) + LENGTH(RAM);
  __stack_limit = __stack_top - __stack_size;
  ASSERT(end <= __stack_limit, "RAM overflow: .data + .bss + the reserved stack do not fit")

  /DISCARD/ : { *(.ARM.attributes.discard) }
}
