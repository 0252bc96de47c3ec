// Compiled with Helium's float instructions on (tests/target/CMakeLists.txt), so that
// scripts/check-no-helium-float.sh can be seen to fail: GCC turns this 4-lane product-sum into
// Helium VMUL.F32 / VADD.F32 on Q registers.
typedef float V4 __attribute__((vector_size(16)));

V4 helium_float_probe(V4 acc, V4 a, V4 b) { return acc + a * b; }
