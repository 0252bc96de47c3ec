# Sourced by target-bench.sh and target-profile.sh: builds one target of each bare-metal preset
# named (default: all four boards) and prints what its ctest test prints on the board, behind a
# line naming the preset and its compiler.
# Usage: run_board_test TARGET TEST_REGEX [preset ...]
run_board_test() {
  local target=$1 test=$2
  shift 2
  local presets=("$@")
  [ "${#presets[@]}" -gt 0 ] || presets=(cortex-m4f cortex-m7 cortex-m55 aarch64-virt)
  scripts/install-cross-deps.sh >/dev/null
  local preset compiler
  for preset in "${presets[@]}"; do
    cmake --preset "${preset}" >/dev/null
    cmake --build --preset "${preset}" --target "${target}" >/dev/null
    compiler=$(sed -n 's/^set(CMAKE_CXX_COMPILER "\(.*\)")$/\1/p' build/"${preset}"/CMakeFiles/*/CMakeCXXCompiler.cmake)
    echo "=== ${preset} ($(basename "${compiler}") $("${compiler}" -dumpfullversion), -O3) ==="
    # ctest runs it on the preset's board; -V shows the output, each line behind "<test number>: ".
    ctest --preset "${preset}" -R "${test}" -V |
      sed -nE 's/^[0-9]+: (Test command: )?//p' | grep -vE '^(Working Directory|Test timeout)'
  done
}
