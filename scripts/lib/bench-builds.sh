# Sourced by the host benchmark scripts: `builds` = the build directories given as arguments, or
# build/release and, when this CPU has AVX2, build/release-v3, and with AVX-512 build/release-v4.
source "$(dirname "${BASH_SOURCE[0]}")/presets.sh"
builds=("$@")
if [ "${#builds[@]}" -eq 0 ]; then
  builds=(build/release)
  if grep -qw avx2 /proc/cpuinfo; then builds+=(build/release-v3); fi
  if has_x86_64_v4; then builds+=(build/release-v4); fi
fi
