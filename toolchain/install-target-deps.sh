#!/usr/bin/env bash
# Installs the cross toolchains and emulators for the flight targets (Debian packages).
# Idempotent and fast when everything is present.
set -euo pipefail
PACKAGES=(
  gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib  # Cortex-M7, bare metal
  qemu-system-arm                                                           # mps2-an500 board
  g++-powerpc-linux-gnu                                                     # PowerPC 750, static
  qemu-user                                                                 # qemu-ppc
  dpkg-dev                                                                  # apt-get source (CppUTest for the targets)
)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ "${#missing[@]}" -eq 0 ] && exit 0
echo "install-target-deps: installing ${missing[*]}" >&2
SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-target-deps: done" >&2
