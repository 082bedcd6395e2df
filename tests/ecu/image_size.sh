#!/bin/sh
# image_size.sh IMAGE.elf - flash and RAM use of an ECU image as key=value lines.
#   flash = every section stored in flash: .text (vector table, code, constants),
#           .ARM.exidx and the initial values of .data
#   ram   = .data + .bss + .stack (the main stack reserved by the linker script)
# Keys are suffixed with the image name: ecu_m3.elf -> ecu_flash_bytes_m3=...,
# golden_m3.elf -> golden_flash_bytes_m3=...
set -eu
img=$1
SIZE=${ARM_SIZE:-arm-none-eabi-size}
base=$(basename "$img" .elf)          # ecu_m3, golden_m4f, ecu_stm32f407
prefix=${base%%_*}                    # ecu / golden
suffix=${base#*_}                     # m3 / m4f / stm32f407
$SIZE -A "$img" | awk -v p="$prefix" -v s="$suffix" '
  $1 == ".text" || $1 == ".ARM.exidx" { flash += $2 }
  $1 == ".data" { flash += $2; ram += $2 }
  $1 == ".bss" || $1 == ".stack" { ram += $2 }
  $1 == ".stack" { stack = $2 }
  END {
    printf "%s_flash_bytes_%s=%d\n", p, s, flash
    printf "%s_ram_bytes_%s=%d\n", p, s, ram
    printf "%s_stack_bytes_%s=%d\n", p, s, stack
  }'
