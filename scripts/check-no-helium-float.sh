#!/usr/bin/env bash
# Fails if a Cortex-M55 binary holds a Helium (MVE) floating-point instruction outside the Helium
# kernels (namespace trajmicro::kernels::helium, kernels/src/helium/helium.hpp). Those instructions
# flush subnormals to zero, which breaks the bit contract unless the call is checked for a flush
# and recomputed, as the Helium kernels do (docs/firmware.md, "Cortex-M55 and Helium").
# A Helium float instruction: a mnemonic with a .f16/.f32 type whose operands name a Q register.
# Prints how many there are inside the Helium kernels and outside.
# Usage: scripts/check-no-helium-float.sh OBJDUMP BINARY
set -euo pipefail
objdump=$1 binary=$2
"${objdump}" -d -C "${binary}" | awk -v binary="${binary}" '
  /^[0-9a-f]+ <.*>:$/ { fn = substr($0, index($0, "<") + 1); fn = substr(fn, 1, length(fn) - 2); next }
  /\tv[a-z0-9]*(\.[a-z0-9]+)*\.f(16|32)(\.[a-z0-9]+)*\t.*q[0-7]/ {
    # The demangled name of a template function starts with its return type.
    if (fn ~ /^([A-Za-z0-9_:]+[ *&]+)?trajmicro::kernels::helium::/) { inside++ }
    else { outside++; if (outside <= 3) first = first "  " fn ": " $0 "\n" }
  }
  END {
    printf "%s: %d Helium float instructions in the Helium kernels, %d outside\n", binary, inside, outside
    if (outside > 0) { printf "the first outside:\n%s", first; exit 1 }
  }'
