/* Memory of QEMU mps2-an385/an386 for the on-target test programs
   (Catch2 binaries are ~0.5 MB): 4 MiB at 0 (vector table at 0), 4 MiB
   RAM at 0x20000000. The heap (newlib sbrk) runs from `end` up to the
   reserved stack. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
__stack_size = 64K;
INCLUDE sections.ld
