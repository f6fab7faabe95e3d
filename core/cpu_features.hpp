// Whether this CPU runs x86-64-v4 code (AVX-512 F, BW, CD, DQ, VL). The kernels compiled once
// per ISA (target_clones) take their hand-written AVX-512 paths only where this holds; those
// paths live in functions with their own target attribute, inlined into the v4 clones.
#pragma once
#include <cstdlib>

namespace tessera {

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
// TESSERA_NO_V4 in the environment turns the hand-written paths off (the v4 clones then run the
// generic lane loops that other CPUs' clones run), so those loops are tested on this machine's
// CPU too (see tests/CMakeLists.txt).
inline bool cpuIsX86V4() {
  __builtin_cpu_init(); // this may run in a static initializer, before libgcc's own
  return __builtin_cpu_supports("x86-64-v4") && !std::getenv("TESSERA_NO_V4");
}
inline const bool kCpuIsV4 = cpuIsX86V4();
// AVX-512 VBMI (byte permutes across a register), not part of x86-64-v4: Ice Lake and Zen 4 on.
// TESSERA_NO_VBMI in the environment turns it off, so the paths that x86-64-v4 CPUs without it
// take (Skylake-X, Cascade Lake) are tested on a CPU that has it (see tests/CMakeLists.txt).
inline bool cpuHasVbmi() {
  return kCpuIsV4 && __builtin_cpu_supports("avx512vbmi") && !std::getenv("TESSERA_NO_VBMI");
}
inline const bool kCpuHasVbmi = cpuHasVbmi();
#else
inline constexpr bool kCpuIsV4 = false;
inline constexpr bool kCpuHasVbmi = false;
#endif

} // namespace tessera
