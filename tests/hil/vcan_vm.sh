#!/bin/bash
# vcan_vm.sh - run one command where a real SocketCAN vcan0 exists.
#
#   tests/hil/vcan_vm.sh [options] -- COMMAND [ARG...]
#
# Where the host kernel offers vcan (root and `ip link add ... type vcan`
# works), COMMAND runs directly on the host.  Otherwise (this project's
# development and CI machines: kernels without CONFIG_CAN) it runs in a
# throwaway QEMU guest (TCG software emulation) booted with Debian's own
# kernel, which has CAN, CAN_RAW and VCAN as modules: a busybox initramfs
# loads them, creates vcan0, mounts the host's / over 9p and runs COMMAND
# chrooted into it, so the host's binaries, libraries and can-utils work
# unchanged.  See docs/hil.md and the team's VCAN-VM.md notes.
#
# The command sees: cwd = the caller's cwd, MS_VCAN=vcan0, MS_HIL_MODE=native|vm,
# MS_HIL_TMP = a fresh per-run folder (also shared with the host), and the
# variables named by --env.
#
# Exit status: COMMAND's own status (taken, in the guest, from a file the guest
# writes - QEMU's exit status is no evidence); 77 when neither native vcan nor
# the guest is possible here (the reason on stderr, line "SKIP-REASON: ...");
# 125 when the guest failed to boot or timed out (its kernel log on stderr).
#
# Options:
#   --timeout S       overall limit for the guest run (default 300 s)
#   --boot-timeout S  the command must start within S s of QEMU's start (default 60)
#   --mode M          auto (default), native, vm
#   --env NAME        pass the host's variable NAME into the command (repeatable)
#   --cache DIR       kernel/initramfs cache (default build/hil/cache)
#   --keep            keep the per-run folder (its path on stderr)
#   --prepare         only build the cache (download, extract, initramfs), run nothing
set -u

timeout_s=300
boot_timeout_s=60
mode=auto
keep=0
prepare=0
envs="PATH HOME LANG MS_HIL_VERBOSE"
cache=""
ksel=""

die_skip() { echo "SKIP-REASON: $*" >&2; exit 77; }
die_infra() { echo "vcan_vm: $*" >&2; exit 125; }
say() { [ -n "${MS_HIL_QUIET:-}" ] || echo "vcan_vm: $*" >&2; }

while [ $# -gt 0 ]; do
  case "$1" in
    --timeout) timeout_s=$2; shift 2 ;;
    --boot-timeout) boot_timeout_s=$2; shift 2 ;;
    --mode) mode=$2; shift 2 ;;
    --env) envs="$envs $2"; shift 2 ;;
    --cache) cache=$2; shift 2 ;;
    --keep) keep=1; shift ;;
    --prepare) prepare=1; shift ;;
    --help|-h) sed -n '2,/^set -u/p' "$0" | sed 's/^# \{0,1\}//; /^set -u/d'; exit 0 ;;
    --) shift; break ;;
    *) echo "vcan_vm: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
case "$mode" in auto|native|vm) ;; *) echo "vcan_vm: --mode '$mode': allowed auto, native, vm" >&2; exit 2 ;; esac
case "$timeout_s$boot_timeout_s" in *[!0-9]*) echo "vcan_vm: --timeout/--boot-timeout must be whole seconds" >&2; exit 2 ;; esac
if [ $prepare -eq 0 ] && [ $# -eq 0 ]; then echo "vcan_vm: no command given (see --help)" >&2; exit 2; fi

here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
[ -n "$cache" ] || cache="$repo/build/hil/cache"

# --- the per-run folder -------------------------------------------------------
new_run_dir() {
  run=$(mktemp -d "${TMPDIR:-/tmp}/ms-hil.XXXXXX") || die_infra "cannot create a temporary folder"
  if [ $keep -eq 1 ]; then echo "vcan_vm: run folder $run" >&2; fi
}
cleanup() {
  if [ -n "${qpid:-}" ]; then kill "$qpid" 2>/dev/null; wait "$qpid" 2>/dev/null; fi
  if [ -n "${run:-}" ] && [ $keep -eq 0 ]; then rm -rf "$run"; fi
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# Write the command as a script (each word quoted), so arguments survive the
# trip into the guest exactly.
write_cmd() { # file
  {
    echo "cd $(printf '%q' "$PWD") || exit 126"
    echo "export MS_VCAN=vcan0 MS_HIL_TMP=$(printf '%q' "$run") MS_HIL_MODE=$1"
    for v in $envs; do
      if [ -n "${!v+x}" ]; then echo "export $v=$(printf '%q' "${!v}")"; fi
    done
    printf 'exec'; printf ' %q' "${cmd[@]}"; echo
  } > "$run/cmd.sh"
}
cmd=("$@")

# --- native vcan --------------------------------------------------------------
native_ok() {
  [ "$(id -u)" = 0 ] || return 1
  command -v ip > /dev/null || return 1
  if ip -d link show vcan0 2>/dev/null | grep -q 'vcan'; then
    ip link set vcan0 up 2>/dev/null; return 0
  fi
  ip link add dev vcan0 type vcan 2>/dev/null || return 1
  ip link set vcan0 up 2>/dev/null || { ip link del vcan0 2>/dev/null; return 1; }
  return 0
}
if [ $prepare -eq 0 ] && [ "$mode" != vm ] && native_ok; then
  new_run_dir
  write_cmd native
  say "native vcan0 available: running on the host"
  bash "$run/cmd.sh"
  exit $?
fi
[ "$mode" = native ] && die_skip "no native vcan here (needs root and a kernel with CONFIG_CAN_VCAN)"

# --- the guest: tools ---------------------------------------------------------
[ "$(uname -m)" = x86_64 ] || die_skip "the QEMU guest needs an x86_64 host (this is $(uname -m))"
qemu=$(command -v qemu-system-x86_64) || die_skip "no native vcan and no qemu-system-x86_64 (apt-get install qemu-system-x86)"
bb=""
for c in /bin/busybox /usr/bin/busybox; do
  if [ -x "$c" ] && ! ldd "$c" > /dev/null 2>&1; then bb=$c; break; fi   # static: ldd fails
done
[ -n "$bb" ] || die_skip "no native vcan and no static busybox (apt-get install busybox-static)"
for t in dpkg-deb xz gzip strings flock; do
  command -v $t > /dev/null || die_skip "no native vcan and no '$t' (apt-get install xz-utils dpkg binutils util-linux)"
done

# --- the guest: kernel, modules, initramfs (cached) ---------------------------
# Modules wanted; their dependencies are resolved from each module's depends=.
want_mods="virtio_pci 9pnet_virtio 9p can can_raw vcan"

prepare_cache() {
  mkdir -p "$cache" || die_skip "cannot create the cache folder $cache"
  exec 9> "$cache/lock"
  flock 9
  if [ -s "$cache/ready" ]; then ksel=$(cat "$cache/ready"); flock -u 9; return 0; fi
  local pkg deb
  pkg=""
  if command -v apt-cache > /dev/null; then
    pkg=$(apt-cache depends linux-image-amd64 2>/dev/null | sed -n 's/^ *Depends: \(linux-image-[0-9][^ ]*\)$/\1/p' | head -n1)
  fi
  deb=$(ls -t "$cache"/linux-image-*.deb 2>/dev/null | head -n1)
  if [ -n "$pkg" ] && ! ls "$cache/$pkg"_*.deb > /dev/null 2>&1; then
    say "downloading $pkg (Debian's kernel, not installed, only unpacked)"
    (cd "$cache" && apt-get download "$pkg" > "$cache/download.log" 2>&1)
    deb=$(ls -t "$cache/$pkg"_*.deb 2>/dev/null | head -n1)
  elif [ -n "$pkg" ]; then
    deb=$(ls -t "$cache/$pkg"_*.deb | head -n1)
  fi
  [ -n "$deb" ] && [ -s "$deb" ] || { flock -u 9; die_skip "no native vcan and no Debian kernel package (apt-get download ${pkg:-of linux-image-amd64} failed; see $cache/download.log)"; }

  local x="$cache/x"
  rm -rf "$x" "$cache/initrd.d"
  mkdir -p "$x"
  say "unpacking $(basename "$deb")"
  dpkg-deb -x "$deb" "$x" || { flock -u 9; die_infra "dpkg-deb -x $deb failed"; }
  local vmlinuz kver
  vmlinuz=$(ls "$x"/boot/vmlinuz-* 2>/dev/null | head -n1)
  [ -n "$vmlinuz" ] || { flock -u 9; die_infra "no boot/vmlinuz-* in $deb"; }
  kver=${vmlinuz##*/vmlinuz-}

  # vmlinux: the xz stream inside the bzImage (QEMU boots the ELF through its
  # PVH note, skipping 2-3 s of in-guest decompression under TCG).
  local off
  off=$(LC_ALL=C grep -obUaP '\xfd7zXZ\x00' "$vmlinuz" | head -n1 | cut -d: -f1)
  [ -n "$off" ] || { flock -u 9; die_infra "no xz payload in $vmlinuz"; }
  tail -c +$((off + 1)) "$vmlinuz" | xz -dc --single-stream > "$cache/vmlinux.tmp" 2>/dev/null
  [ "$(head -c 4 "$cache/vmlinux.tmp" | od -An -tx1 | tr -d ' ')" = 7f454c46 ] || { flock -u 9; die_infra "the xz payload of $vmlinuz is not an ELF vmlinux"; }
  mv "$cache/vmlinux.tmp" "$cache/vmlinux-$kver"

  # Modules in dependency order (no modules.dep needed): depth-first over depends=.
  local mdir="$x/lib/modules/$kver/kernel" idx="$cache/modindex"
  find "$mdir" -name '*.ko' | while read -r f; do
    b=${f##*/}; b=${b%.ko}; echo "${b//-/_} $f"
  done > "$idx"
  local order=""
  visit() {
    local m=${1//-/_} f d
    case " $order " in *" $m "*) return 0 ;; esac
    f=$(awk -v m="$m" '$1 == m { print $2; exit }' "$idx")
    [ -n "$f" ] || return 0        # built into the kernel
    for d in $(strings "$f" | sed -n 's/^depends=//p' | tr ',' ' '); do visit "$d"; done
    order="$order $m"
  }
  for m in $want_mods; do visit "$m"; done

  local r="$cache/initrd.d"
  mkdir -p "$r"/bin "$r"/lib/modules "$r"/proc "$r"/sys "$r"/dev "$r"/mnt "$r"/tmp
  cp "$bb" "$r/bin/busybox"
  for m in $order; do
    cp "$(awk -v m="$m" '$1 == m { print $2; exit }' "$idx")" "$r/lib/modules/$m.ko"
  done
  echo "$order" > "$r/lib/modules/order"
  cp "$here/guest_init.sh" "$r/init"
  chmod 755 "$r/init"
  (cd "$r" && find . | "$bb" cpio -o -H newc 2>/dev/null | gzip -1 > "$cache/initramfs-$kver.cpio.gz.tmp") &&
    mv "$cache/initramfs-$kver.cpio.gz.tmp" "$cache/initramfs-$kver.cpio.gz" || { flock -u 9; die_infra "building the initramfs failed"; }
  # The unpacked package (~400 MB) is not needed any more.
  rm -rf "$x" "$r" "$idx"
  echo "$kver" > "$cache/ready"
  ksel=$kver
  say "cached kernel $kver, modules:$order"
  flock -u 9
}
prepare_cache
# A changed guest_init.sh must not be shadowed by a stale cached initramfs.
if [ "$here/guest_init.sh" -nt "$cache/initramfs-$ksel.cpio.gz" ]; then
  rm -f "$cache/ready"; prepare_cache
fi
[ $prepare -eq 1 ] && { echo "vcan_vm: cache ready: kernel $ksel in $cache"; exit 0; }

# --- the guest: boot ----------------------------------------------------------
new_run_dir
write_cmd vm
: > "$run/console.log"
show_console() {
  echo "---- guest kernel console ($run/console.log) ----" >&2
  tail -n 60 "$run/console.log" >&2
  echo "---- end of console ----" >&2
}

# KVM is not used: on these hosts /dev/kvm exists without kvm_intel/kvm_amd,
# and a KVM guest dies with an emulation failure and then *pauses*.
"$qemu" -accel tcg,thread=multi -cpu max -m 1024 -smp 1 \
  -nodefaults -no-user-config -display none -no-reboot \
  -kernel "$cache/vmlinux-$ksel" -initrd "$cache/initramfs-$ksel.cpio.gz" \
  -append "console=ttyS0 panic=-1 oops=panic quiet loglevel=4 mitigations=off msrun=$run" \
  -chardev file,id=con,path="$run/console.log" -serial chardev:con \
  -chardev stdio,id=out,signal=off -serial chardev:out \
  -fsdev local,id=hostroot,path=/,security_model=none,multidevs=remap \
  -device virtio-9p-pci,fsdev=hostroot,mount_tag=hostroot \
  < /dev/null &
qpid=$!

t0=$(date +%s)
started=0
why=""
while kill -0 "$qpid" 2>/dev/null; do
  now=$(date +%s)
  if [ $started -eq 0 ] && grep -q 'MS-GUEST-CMD-START' "$run/console.log" 2>/dev/null; then started=1; fi
  if [ $started -eq 0 ] && [ $((now - t0)) -ge "$boot_timeout_s" ]; then
    why="the guest did not start the command within ${boot_timeout_s} s (boot watchdog)"; break
  fi
  if [ $((now - t0)) -ge "$timeout_s" ]; then
    why="the guest run exceeded the overall timeout of ${timeout_s} s"; break
  fi
  sleep 0.2
done
if [ -n "$why" ]; then
  kill "$qpid" 2>/dev/null; sleep 0.5; kill -9 "$qpid" 2>/dev/null
  wait "$qpid" 2>/dev/null; qpid=""
  show_console
  die_infra "$why"
fi
wait "$qpid" 2>/dev/null; qpid=""

if [ -s "$run/status" ]; then
  st=$(cat "$run/status")
  case "$st" in *[!0-9]*|'') show_console; die_infra "the guest wrote a malformed status '$st'" ;; esac
  if [ "$st" -ne 0 ] && [ -n "${MS_HIL_VERBOSE:-}" ]; then show_console; fi
  exit "$st"
fi
show_console
if grep -q 'MS-GUEST-SETUP-FAILED' "$run/console.log"; then
  die_infra "the guest could not set up vcan0 or the 9p root (see the console above)"
fi
die_infra "the guest ended without writing a result"
