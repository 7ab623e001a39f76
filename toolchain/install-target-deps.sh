#!/usr/bin/env bash
# Installs the cross toolchains and emulators for the flight targets (Debian packages).
# Idempotent and fast when everything is present.
set -euo pipefail
PACKAGES=(
  gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib  # Cortex-M7, bare metal
  qemu-system-arm                                                           # mps2-an500 board
  g++-powerpc-linux-gnu                                                     # PowerPC 750, static
  qemu-user                                                                 # qemu-ppc
  dpkg-dev                                                                  # apt-get source (CppUTest, qemu's plugin header)
  libglib2.0-dev pkg-config xz-utils                                        # the TCG counting plugin (make target-perf)
)
exec "$(dirname "$0")/apt-ensure.sh" "${PACKAGES[@]}"
