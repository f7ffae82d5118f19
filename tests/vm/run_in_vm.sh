#!/usr/bin/env bash
# Runs a command inside a throw-away qemu guest whose kernel has SocketCAN and a vcan0 bus.
#
#   tests/vm/run_in_vm.sh [--timeout SECONDS] [--keep] -- COMMAND [ARGS...]
#
# For hosts whose kernel lacks CAN (CONFIG_CAN unset). The guest boots the host's Debian kernel
# (/boot/vmlinuz-<kver>) under qemu with software emulation (TCG; KVM is not required), from a
# small busybox initramfs that loads, in the order `modprobe --show-depends` gives, the virtio,
# 9p and CAN modules (virtio_pci, 9pnet_virtio, 9p, can, can-raw, can-dev, vcan). The host's / is
# shared over virtio-9p and the guest chroots into it, so COMMAND sees the host's files (same
# paths, same binaries and libraries) and runs in the current directory. In the guest: vcan0 and
# lo are up, there is no network device (-net none), and FSW_IN_VM=1 and FSW_REQUIRE_CAN=1 are
# set so that CAN tests fail instead of skipping.
#
# Exit status: COMMAND's status; 77 if this host cannot run the VM (missing qemu, kernel,
# busybox-static or modules: install them with cmake/install-deps.sh); 124 on timeout; 125 if
# the guest died without reporting a status. Needs root only for reading /boot (Debian makes
# vmlinuz readable by root alone).
set -uo pipefail

timeout_s=240
keep=0
while [ $# -gt 0 ]; do
  case "$1" in
    --timeout) timeout_s="$2"; shift 2 ;;
    --keep) keep=1; shift ;;
    --) shift; break ;;
    *) break ;;
  esac
done
[ $# -gt 0 ] || { echo "usage: $0 [--timeout s] -- command [args...]" >&2; exit 2; }

skip() { echo "run_in_vm: SKIP: $*" >&2; exit 77; }

qemu=$(command -v qemu-system-x86_64) || skip "qemu-system-x86_64 not installed (Debian package qemu-system-x86)"
busybox=""
for b in /bin/busybox /usr/bin/busybox; do
  if [ -x "$b" ] && ! ldd "$b" >/dev/null 2>&1; then   # ldd fails on static executables
    busybox="$b"; break
  fi
done
[ -n "$busybox" ] || skip "no statically linked busybox (Debian package busybox-static)"
command -v modprobe >/dev/null || skip "modprobe not installed (Debian package kmod)"

kver="${FSW_VM_KVER:-}"
if [ -z "$kver" ]; then
  for k in $(ls -1 /boot 2>/dev/null | sed -n 's/^vmlinuz-//p' | sort -V -r); do
    if [ -d "/lib/modules/$k" ]; then kver="$k"; break; fi
  done
fi
[ -n "$kver" ] || skip "no /boot/vmlinuz-<kver> with matching /lib/modules (Debian package linux-image-amd64)"
kernel="/boot/vmlinuz-$kver"
[ -r "$kernel" ] || skip "$kernel not readable (run as root)"

work=$(mktemp -d /tmp/fsw-vm.XXXXXX)
cleanup() { [ "$keep" = 1 ] && echo "run_in_vm: kept $work" >&2 || rm -rf "$work"; }
trap cleanup EXIT
root="$work/initramfs"
mkdir -p "$root"/{bin,dev,proc,sys,host,lib/modules}
cp "$busybox" "$root/bin/busybox"

# Modules in dependency order, each once.
: > "$root/modules.order"
for m in virtio_pci 9pnet_virtio 9p can_raw vcan; do
  deps=$(modprobe -S "$kver" --show-depends "$m" 2>/dev/null) || skip "module $m not available for $kver"
  while read -r verb path _; do
    [ "$verb" = insmod ] || continue      # "builtin ..." lines need nothing
    grep -qxF "$path" "$root/modules.order" && continue
    mkdir -p "$root$(dirname "$path")"
    cp "$path" "$root$path"
    echo "$path" >> "$root/modules.order"
  done <<< "$deps"
done

# The command, quoted for the guest shell, run from the current directory.
{
  printf 'cd %q || exit 126\n' "$PWD"
  printf 'export FSW_IN_VM=1 FSW_REQUIRE_CAN=1 HOME=/root PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin\n'
  printf 'ip link set lo up\n'
  printf 'ip link add dev vcan0 type vcan && ip link set vcan0 up || exit 125\n'
  printf '%q ' "$@"
  printf '\n'
} > "$root/cmd.sh"

cat > "$root/init" <<'INIT'
#!/bin/busybox sh
/bin/busybox --install -s /bin
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev
for m in $(cat /modules.order); do insmod "$m" || echo "run_in_vm: insmod $m failed"; done
if mount -t 9p -o trans=virtio,version=9p2000.L,msize=262144 hostroot /host; then
  mount -t proc proc /host/proc
  mount -t sysfs sys /host/sys
  mount -t devtmpfs dev /host/dev
  mkdir -p /host/dev/pts /host/dev/shm
  mount -t devpts devpts /host/dev/pts
  mount -t tmpfs shm /host/dev/shm
  cp /cmd.sh /host/dev/shm/fsw-vm-cmd.sh
  chroot /host /bin/sh /dev/shm/fsw-vm-cmd.sh
  rc=$?
else
  echo "run_in_vm: mounting the host root over 9p failed"
  rc=125
fi
echo "FSW-VM-EXIT-STATUS=$rc"
sync
poweroff -f
INIT
chmod +x "$root/init"
(cd "$root" && find . | "$busybox" cpio -o -H newc 2>/dev/null | gzip -1 > "$work/initramfs.gz") ||
  skip "could not build the initramfs"

log="$work/console.log"
echo "run_in_vm: booting $kernel (TCG) to run: $*" >&2
timeout --kill-after=10 "$timeout_s" "$qemu" -accel tcg -cpu max -m 2048 -smp 1 \
  -nographic -no-reboot -monitor none -serial stdio -net none \
  -kernel "$kernel" -initrd "$work/initramfs.gz" \
  -append "console=ttyS0 quiet loglevel=3 panic=-1 rdinit=/init" \
  -virtfs local,path=/,mount_tag=hostroot,security_model=passthrough,multidevs=remap,id=hostroot \
  < /dev/null 2>&1 | tee "$log" | sed -u '/^FSW-VM-EXIT-STATUS=/d'
qrc=${PIPESTATUS[0]}
if [ "$qrc" = 124 ] || [ "$qrc" = 137 ]; then
  echo "run_in_vm: timed out after ${timeout_s}s" >&2
  exit 124
fi
status=$(sed -n 's/^FSW-VM-EXIT-STATUS=\([0-9]*\).*/\1/p' "$log" | tail -1)
if [ -z "$status" ]; then
  echo "run_in_vm: guest ended without reporting a status (qemu exit $qrc)" >&2
  exit 125
fi
exit "$status"
