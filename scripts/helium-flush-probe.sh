#!/usr/bin/env bash
# Shows, on QEMU's mps3-an547 (Cortex-M55), that Helium's float instructions flush subnormals to
# zero and set FPSCR's IDC / UFC flags, against the scalar FPU (docs/firmware.md, "Cortex-M55 and
# Helium"). Builds a small bare-metal probe with the project's startup code and board script.
# Usage: scripts/helium-flush-probe.sh
set -euo pipefail
cd "$(dirname "$0")/.."
boards=toolchains/boards
work=$(mktemp -d)
trap 'rm -rf "${work}"' EXIT
cat > "${work}/probe.c" <<'C'
#include <arm_mve.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
static uint32_t fpscr(void) { uint32_t v; __asm volatile("vmrs %0, fpscr" : "=r"(v) : : "memory"); return v; }
static void clear(void) { uint32_t v = fpscr() & ~0x9Fu; __asm volatile("vmsr fpscr, %0" : : "r"(v) : "memory"); }
static uint32_t bits(float f) { uint32_t u; memcpy(&u, &f, 4); return u; }
static void helium_mul(const char* what, float a, float b) {
  clear();
  float32x4_t r = vmulq_f32(vdupq_n_f32(a), vdupq_n_f32(b));
  __asm volatile("" : : "w"(r) : "memory");
  printf("helium %-24s %08lx flags %02lx\n", what, (unsigned long)bits(vgetq_lane_f32(r, 0)), (unsigned long)(fpscr() & 0x9F));
}
int main(void) {
  volatile float sub = 1e-39f, half = 0.5f, tiny = 1e-20f, three = 3.0f, p = 1.5e-38f, q = -1.2e-38f;
  helium_mul("1e-39 * 0.5", sub, half);
  helium_mul("1e-20 * 1e-20", tiny, tiny);
  helium_mul("3 * 0.5", three, half);
  clear();
  float32x4_t s = vaddq_f32(vdupq_n_f32(p), vdupq_n_f32(q));
  __asm volatile("" : : "w"(s) : "memory");
  printf("helium %-24s %08lx flags %02lx\n", "1.5e-38 - 1.2e-38", (unsigned long)bits(vgetq_lane_f32(s, 0)), (unsigned long)(fpscr() & 0x9F));
  const char* names[] = {"1e-39 * 0.5", "1e-20 * 1e-20", "3 * 0.5", "1.5e-38 - 1.2e-38"};
  for (int i = 0; i < 4; ++i) {
    clear();
    volatile float r = i == 0 ? sub * half : i == 1 ? tiny * tiny : i == 2 ? three * half : p + q;
    printf("scalar %-24s %08lx flags %02lx\n", names[i], (unsigned long)bits(r), (unsigned long)(fpscr() & 0x9F));
  }
  return 0;
}
C
arm-none-eabi-gcc -mcpu=cortex-m55 -mthumb -mfloat-abi=hard -O2 -std=gnu11 -nostartfiles --specs=rdimon.specs \
  -L"${boards}" -T"${boards}/mps3-an547.ld" -I"${boards}" "${work}/probe.c" "${boards}/cortex-m-startup.c" -o "${work}/probe.elf"
timeout 30 qemu-system-arm -M mps3-an547 -nographic -semihosting -kernel "${work}/probe.elf"
