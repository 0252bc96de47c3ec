# Sourced by run-tests.sh and target-digests.sh: every preset the test command builds and runs,
# those that need the cross toolchains (scripts/install-cross-deps.sh), and those that need AVX2.
all_presets=(release asan fuzz clang-release release-v3 gcc-O0 clang-O0 gcc-O2 clang-O2 aarch64 riscv64 cortex-m4f cortex-m7 cortex-m55 aarch64-virt)
cross_presets=" aarch64 riscv64 cortex-m4f cortex-m7 cortex-m55 aarch64-virt "
# Presets whose code needs AVX2 on the machine that runs the tests.
avx2_presets=" release-v3 "
