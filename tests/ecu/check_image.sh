#!/bin/sh
# check_image.sh KIND IMAGE.elf - fail (exit 1) when a linked ECU image contains
# what the steering node must not depend on.
#   every image:      soft-float helpers of libgcc (__aeabi_f*/d*, __addsf3, ...),
#                     the malloc family, stdio / newlib start-up
#   KIND=production:  also semihosting (bkpt 0xAB faults on a board without debugger)
#   Cortex-M4F image: also any FP/SIMD instruction (v* mnemonics): the image is
#                     built with the hard-float ABI, so FP use would be inline VFP code
# Prints one line per image: "image-check OK <image>: ..." or the offending names.
set -u
kind=$1; img=$2
NM=${ARM_NM:-arm-none-eabi-nm}
OBJDUMP=${ARM_OBJDUMP:-arm-none-eabi-objdump}
READELF=${ARM_READELF:-arm-none-eabi-readelf}
[ -f "$img" ] || { echo "image-check FAIL $img: no such file"; exit 1; }

syms=$($NM "$img" | awk '{print $NF}') || { echo "image-check FAIL $img: nm failed"; exit 1; }
softfloat='^(__aeabi_c?[fd][a-z0-9]*|__aeabi_[ilu]+2[fd]|__aeabi_[fd]2[a-z0-9]+|__(add|sub|mul|div|neg|cmp|eq|ne|lt|le|gt|ge|unord)[sdt]f[23]|__(float|fix|fixuns|extend|trunc)[a-z0-9]*[sdt]f[a-z0-9]*|__(pack|unpack)[sdt]f|__(fp|sf|df)_[a-z0-9_]*)$'
heap='^(malloc|free|calloc|realloc|reallocf|memalign|aligned_alloc|posix_memalign|_malloc_r|_free_r|_calloc_r|_realloc_r|_sbrk|sbrk|_sbrk_r|__malloc_lock|__end__|end)$'
stdio='^(printf|puts|putchar|fprintf|sprintf|snprintf|vprintf|vsnprintf|_printf_r|_vfprintf_r|_write|_write_r|_read|_start|_exit|initialise_monitor_handles|__libc_init_array)$'
bad=$(printf '%s\n' "$syms" | grep -E "$softfloat|$heap|$stdio" | sort -u | tr '\n' ' ')
if [ "$kind" = production ]; then
  semi=$(printf '%s\n' "$syms" | grep -E '^ecu_semihost_' | sort -u | tr '\n' ' ')
  bad="$bad$semi"
  if $OBJDUMP -d "$img" | grep -qiE 'bkpt[[:space:]]+0x00ab'; then bad="${bad}bkpt-0xAB "; fi
fi
nfp=0
if $READELF -A "$img" | grep -q 'Tag_ABI_VFP_args: VFP registers'; then
  nfp=$($OBJDUMP -d "$img" | awk -F'\t' 'NF >= 3 && $3 ~ /^v[a-z]/ {n++} END {print n+0}')
  if [ "$nfp" -ne 0 ]; then
    first=$($OBJDUMP -d "$img" | awk -F'\t' 'NF >= 3 && $3 ~ /^v[a-z]/ {print $3; exit}')
    bad="${bad}${nfp}-FP-instructions(first:${first}) "
  fi
fi
if [ -n "$bad" ]; then
  echo "image-check FAIL $img ($kind): forbidden: $bad"
  exit 1
fi
echo "image-check OK $img ($kind): no soft-float helper, no malloc family, no stdio$([ "$kind" = production ] && echo ', no semihosting')$($READELF -A "$img" | grep -q 'VFP registers' && echo ', 0 FP instructions (hard-float ABI)')"
