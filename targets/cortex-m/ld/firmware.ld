/* The firmware's budget as memory regions, so the link fails when it is
   exceeded: 32 KiB flash, 8 KiB RAM of which 2 KiB stack (Cortex-M4F at
   -Os, 65-state agent). Placed where QEMU mps2-an385/an386 has memory;
   on a real board change the ORIGINs only. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 32K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 8K
}
__stack_size = 2K;
INCLUDE sections.ld
