#!/usr/bin/env bash
# Fails if a Cortex-M55 binary holds a Helium (MVE) floating-point instruction: those flush
# subnormals to zero, which breaks the bit contract (docs/firmware.md, "Cortex-M55 and Helium").
# An MVE float instruction is one whose mnemonic has a .f16/.f32 type and whose operands name a
# Q register.
# Usage: scripts/check-no-helium-float.sh OBJDUMP BINARY
set -euo pipefail
objdump=$1 binary=$2
found=$("${objdump}" -d "${binary}" | grep -E $'\tv[a-z0-9]*(\\.[a-z0-9]+)*\\.f(16|32)(\\.[a-z0-9]+)*\t.*\\bq[0-7]\\b' || true)
if [ -n "${found}" ]; then
  echo "${binary}: $(printf '%s\n' "${found}" | wc -l) Helium float instructions, the first:"
  printf '%s\n' "${found}" | head -3
  exit 1
fi
echo "${binary}: no Helium float instruction"
