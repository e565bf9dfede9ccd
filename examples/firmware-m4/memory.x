/* Arm MPS2 FPGA image AN386 (Cortex-M4), as QEMU's mps2-an386 models it. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   : ORIGIN = 0x20000000, LENGTH = 4M
}
