#!/bin/busybox sh
# /init of the vcan_vm.sh guest (busybox initramfs).
# Loads the CAN/9p/virtio modules in the order vcan_vm.sh resolved, creates
# vcan0, mounts the host's / over 9p, runs the command script chrooted into it
# with its output on the second serial port, writes the exit status into the
# per-run folder (on the host) and powers off.  Kernel messages and the markers
# below go to the first serial port (the host's console log).
/bin/busybox --install -s /bin
export PATH=/bin
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev

fail() { echo "MS-GUEST-SETUP-FAILED: $*" > /dev/ttyS0; sync; poweroff -f; sleep 5; }

run=""
for a in $(cat /proc/cmdline); do
  case "$a" in msrun=*) run=${a#msrun=} ;; esac
done
[ -n "$run" ] || fail "no msrun= on the kernel command line"

for m in $(cat /lib/modules/order); do
  insmod /lib/modules/$m.ko > /dev/ttyS0 2>&1 || fail "insmod $m"
done
ip link set lo up
ip link add dev vcan0 type vcan || fail "ip link add dev vcan0 type vcan"
ip link set vcan0 up || fail "ip link set vcan0 up"

mount -t 9p -o trans=virtio,version=9p2000.L,msize=262144,access=any,cache=none hostroot /mnt \
  || fail "mount of the host's / over 9p"
mount -t proc proc /mnt/proc || fail "mount proc in the chroot"
mount -t sysfs sys /mnt/sys || fail "mount sysfs in the chroot"
mount -t devtmpfs dev /mnt/dev || fail "mount devtmpfs in the chroot"
mkdir -p /mnt/dev/shm && mount -t tmpfs -o size=256m tmp /mnt/dev/shm || fail "tmpfs on /dev/shm"
# Monitors keep up with lockstep bursts only with large receive buffers.
echo 16777216 > /proc/sys/net/core/rmem_max
[ -f "/mnt$run/cmd.sh" ] || fail "no $run/cmd.sh on the host"

stty -F /dev/ttyS1 raw -echo
echo "MS-GUEST-CMD-START" > /dev/ttyS0
chroot /mnt /bin/sh "$run/cmd.sh" < /dev/null > /dev/ttyS1 2>&1
st=$?
echo "$st" > "/mnt$run/status.tmp" && mv "/mnt$run/status.tmp" "/mnt$run/status"
echo "MS-GUEST-CMD-END status=$st" > /dev/ttyS0
sync
umount /mnt/dev/shm 2>/dev/null
umount /mnt/dev /mnt/sys /mnt/proc 2>/dev/null
umount /mnt 2>/dev/null
poweroff -f
