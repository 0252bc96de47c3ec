#!/usr/bin/env bash
# Installs the firmware-target toolchains and emulators from Debian's archive (toolchains/README.md).
# Kept apart from install-deps.sh so a host-only build never needs them. Idempotent.
#   g++-aarch64-linux-gnu, g++-riscv64-linux-gnu  - Linux cross compilers (tests run under qemu-user)
#   qemu-user                                      - qemu-aarch64 / qemu-riscv64
#   gcc-arm-none-eabi, libnewlib-arm-none-eabi,
#   libstdc++-arm-none-eabi-newlib                 - bare-metal Cortex-M4F / M7 with newlib
#   qemu-system-arm                                - mps2-an386 (M4) / mps2-an500 (M7) boards, and
#                                                    qemu-system-aarch64 (virt board)
#   picolibc-aarch64-linux-gnu                     - C library for bare-metal aarch64 (semihosting)
#   googletest                                     - its sources, built by each cross preset
set -euo pipefail
packages=(g++-aarch64-linux-gnu g++-riscv64-linux-gnu qemu-user gcc-arm-none-eabi libnewlib-arm-none-eabi
          libstdc++-arm-none-eabi-newlib qemu-system-arm picolibc-aarch64-linux-gnu googletest
          python3)  # python3: the Cortex-M7 footprint report (scripts/footprint.py)
source "$(dirname "$0")/lib/apt-install.sh"
apt_install install-cross-deps "${packages[@]}"
