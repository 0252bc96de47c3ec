#!/usr/bin/env bash
# Fails if the firmware libraries (core, kernels) reference the heap, libm transcendentals,
# iostream, exceptions or RTTI. Usage: [NM=<target nm>] check_firmware_symbols.sh LIB.a [LIB.a ...]
set -euo pipefail
forbidden='^(malloc|calloc|realloc|free|aligned_alloc|posix_memalign|_Znwm|_Znam|_ZnwmSt11align_val_t|_ZdlPv|_ZdaPv|_ZdlPvm|__cxa_allocate_exception|__cxa_throw|__gxx_personality_v0|_ZTVN10__cxxabiv1|_ZSt4cout|_ZSt4cerr|_ZNSt8ios_base4Init|exp|expf|expm1f|log|logf|log1pf|sin|sinf|cos|cosf|sincosf|tan|tanf|tanh|tanhf|atan2f|acosf|erff|powf|sqrt|sqrtf)$'
status=0
for lib in "$@"; do
  bad=$("${NM:-nm}" -u --format=just-symbols "$lib" | sort -u | grep -E "$forbidden" || true)
  if [ -n "$bad" ]; then
    echo "FAIL: $lib references forbidden symbols:"
    echo "$bad" | sed 's/^/  /'
    status=1
  else
    echo "ok: $lib ($("${NM:-nm}" -u --format=just-symbols "$lib" | sort -u | wc -l) undefined symbols, none forbidden)"
  fi
done
exit $status
