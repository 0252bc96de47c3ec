# Sourced by run-tests.sh and target-digests.sh: every preset the test command builds and runs,
# those that need the cross toolchains (scripts/install-cross-deps.sh), and those that need AVX2 or
# AVX-512 on the machine that runs the tests (run-tests.sh skips them, with a line, elsewhere).
all_presets=(release asan fuzz clang-release release-v3 release-v4 lanes16 gcc-O0 clang-O0 gcc-O2 clang-O2 aarch64 riscv64 cortex-m4f cortex-m7 cortex-m55 aarch64-virt)
cross_presets=" aarch64 riscv64 cortex-m4f cortex-m7 cortex-m55 aarch64-virt "
avx2_presets=" release-v3 lanes16 "
avx512_presets=" release-v4 "
# Whether this CPU runs x86-64-v4 code: AVX-512 F, BW, CD, DQ and VL.
has_x86_64_v4() {
  local flag
  for flag in avx512f avx512bw avx512cd avx512dq avx512vl; do grep -qw "$flag" /proc/cpuinfo || return 1; done
}
