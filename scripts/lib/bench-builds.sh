# Sourced by the host benchmark scripts: `builds` = the build directories given as arguments, or
# build/release and, when this CPU has AVX2, build/release-v3.
builds=("$@")
if [ "${#builds[@]}" -eq 0 ]; then
  builds=(build/release)
  if grep -qw avx2 /proc/cpuinfo; then builds+=(build/release-v3); fi
fi
