// Whether this CPU runs x86-64-v4 code (AVX-512 F, BW, CD, DQ, VL). The kernels compiled once
// per ISA (target_clones) take their hand-written AVX-512 paths only where this holds; those
// paths live in functions with their own target attribute, inlined into the v4 clones.
#pragma once

namespace tessera {

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
inline bool cpuIsX86V4() {
  __builtin_cpu_init(); // this may run in a static initializer, before libgcc's own
  return __builtin_cpu_supports("x86-64-v4");
}
inline const bool kCpuIsV4 = cpuIsX86V4();
// AVX-512 VBMI (byte permutes across a register), not part of x86-64-v4: Ice Lake and Zen 4 on.
inline const bool kCpuHasVbmi = kCpuIsV4 && __builtin_cpu_supports("avx512vbmi");
#else
inline constexpr bool kCpuIsV4 = false;
inline constexpr bool kCpuHasVbmi = false;
#endif

} // namespace tessera
