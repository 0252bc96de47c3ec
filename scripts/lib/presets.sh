# Sourced by run-tests.sh and target-digests.sh: every preset the test command builds and runs,
# and those that need the cross toolchains (scripts/install-cross-deps.sh).
all_presets=(release debug asan clang-release gcc-O2 clang-O2 aarch64 riscv64 cortex-m4f cortex-m7 aarch64-virt)
cross_presets=" aarch64 riscv64 cortex-m4f cortex-m7 aarch64-virt "
