#!/bin/sh
# ecu_bench.sh - flash/RAM use of the ECU images (key=value lines; `make bench`).
#   ecu_flash_bytes_m3 / ecu_ram_bytes_m3, ecu_flash_bytes_m4f / ecu_ram_bytes_m4f:
#   the production images; ecu_flash_bytes= / ecu_ram_bytes= repeat the M4F one.
set -u
cd "$(dirname "$0")/../.." || exit 2
if ! command -v arm-none-eabi-gcc >/dev/null 2>&1; then
  echo "ecu_bench: skipped, arm-none-eabi-gcc not installed" >&2
  if command -v qemu-system-arm >/dev/null 2>&1 && make --no-print-directory ecu-bench-images > /dev/null; then
  out=$(mktemp) || exit 2
  for c in m3:mps2-an385:cortex-m3 m4f:mps2-an386:cortex-m4; do
    cpu=${c%%:*}; rest=${c#*:}; mach=${rest%%:*}; qcpu=${rest#*:}
    : > "$out"
    if timeout 120 qemu-system-arm -M "$mach" -cpu "$qcpu" -icount shift=0 -nographic -monitor none \
         -serial none -chardev file,id=semi,path="$out" \
         -semihosting-config enable=on,target=native,chardev=semi -kernel "build/ecu/bench_$cpu.elf" \
         > /dev/null 2>&1; then
      grep -E '^ecu_[a-z_]+_insns_[a-z0-9]+=[0-9]+$' "$out"
    else
      echo "ecu_bench: emulated instruction count failed on $cpu: $(head -n 2 "$out")" >&2
    fi
  done
  rm -f "$out"
else
  echo "ecu_bench: no emulated instruction counts (qemu-system-arm missing or bench images failed)" >&2
fi
exit 0
fi
make --no-print-directory ecu-images > /dev/null || { echo "ecu_bench: make ecu-images failed" >&2; exit 1; }
for img in build/ecu/ecu_m3.elf build/ecu/ecu_m4f.elf build/ecu/ecu_stm32f407.elf; do
  sh tests/ecu/image_size.sh "$img" || exit 1
done
sh tests/ecu/image_size.sh build/ecu/ecu_m4f.elf | sed -n 's/^ecu_\(flash\|ram\)_bytes_m4f=/ecu_\1_bytes=/p'
for img in build/ecu/golden_m3.elf build/ecu/golden_m4f.elf; do
  [ -f "$img" ] && sh tests/ecu/image_size.sh "$img"
done
if command -v qemu-system-arm >/dev/null 2>&1 && make --no-print-directory ecu-bench-images > /dev/null; then
  out=$(mktemp) || exit 2
  for c in m3:mps2-an385:cortex-m3 m4f:mps2-an386:cortex-m4; do
    cpu=${c%%:*}; rest=${c#*:}; mach=${rest%%:*}; qcpu=${rest#*:}
    : > "$out"
    if timeout 120 qemu-system-arm -M "$mach" -cpu "$qcpu" -icount shift=0 -nographic -monitor none \
         -serial none -chardev file,id=semi,path="$out" \
         -semihosting-config enable=on,target=native,chardev=semi -kernel "build/ecu/bench_$cpu.elf" \
         > /dev/null 2>&1; then
      grep -E '^ecu_[a-z_]+_insns_[a-z0-9]+=[0-9]+$' "$out"
    else
      echo "ecu_bench: emulated instruction count failed on $cpu: $(head -n 2 "$out")" >&2
    fi
  done
  rm -f "$out"
else
  echo "ecu_bench: no emulated instruction counts (qemu-system-arm missing or bench images failed)" >&2
fi
exit 0
