/* The firmware's budget as memory regions, so the link fails when it is
   exceeded: 32 KiB flash, 8 KiB RAM of which 2 KiB stack (Cortex-M4F at
   -Os, 65-state agent). Placed where QEMU mps2-an385/an386 has memory;
   on a real board change the ORIGINs only.
   NORFAKE is RAM that stands in for the part's NOR flash under QEMU
   (store::nor_flash_fake); it is not part of either budget. It is the
   MPS2's 16 MiB PSRAM at 0x21000000, QEMU's machine RAM ("mps.ram"),
   which -machine memory-backend= can back with a file
   (targets/cortex-m/run-board --flash). */
MEMORY
{
  FLASH   (rx)  : ORIGIN = 0x00000000, LENGTH = 32K
  RAM     (rwx) : ORIGIN = 0x20000000, LENGTH = 8K
  NORFAKE (rw)  : ORIGIN = 0x21000000, LENGTH = 64K
}
__stack_size = 2K;
INCLUDE sections.ld

/* No section goes there (QEMU would treat one as a ROM image and refuse a
   -device loader file over it): code takes the address from these. */
__nor_fake_start = ORIGIN(NORFAKE);
__nor_fake_size = LENGTH(NORFAKE);
