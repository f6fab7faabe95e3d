// Shader modules: C++ ports of WGSL entry points plus the reflection WebGPU derives from the WGSL
// (bindings used, vertex inputs, inter-stage variables, fragment outputs). layout: "auto" and
// all interface validation work from this reflection, exactly as they would from the WGSL.
#pragma once
#include "core/binding.hpp"
#include "core/lanes.hpp"
#include "core/limits.hpp"

#include <array>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

namespace tessera {

enum class ShaderBaseType : uint8_t { F32, U32, I32 };
enum class InterpolationType : uint8_t { Perspective, Linear, Flat };
enum class InterpolationSampling : uint8_t { Center, Centroid, Sample };

struct BindingReflection {
  uint32_t group = 0, binding = 0;
  enum class Kind {
    UniformBuffer,
    StorageBuffer,
    ReadOnlyStorageBuffer,
    Texture,
    DepthTexture,
    Sampler,
    ComparisonSampler
  } kind = Kind::UniformBuffer;
  TextureViewDimension viewDimension = TextureViewDimension::D2; // textures
  TextureSampleType sampleType = TextureSampleType::Float;       // texture_2d<f32>: Float
  uint64_t minBindingSize = 0;                                   // buffers: the struct's size
};

// A texture and a sampler used together in one textureSample* call (the spec validates filtering
// samplers against unfilterable textures per such pair).
struct TextureSamplerPair {
  uint32_t textureGroup, textureBinding, samplerGroup, samplerBinding;
};

struct StageVariable {
  uint32_t location = 0;
  ShaderBaseType type = ShaderBaseType::F32;
  uint8_t components = 4;
  InterpolationType interpolation = InterpolationType::Perspective;
  InterpolationSampling sampling = InterpolationSampling::Center;
};

enum class ShaderStageKind { Vertex, Fragment };

// Per-vertex invocation. Attributes arrive converted to the shader type per WebGPU's vertex
// format rules (integers stored as their bits in the float slots).
struct VertexInvocation {
  uint32_t vertexIndex = 0, instanceIndex = 0;
  std::array<std::array<float, 4>, kMaxVertexAttributes> attributes{};
  std::array<float, 4> position{0, 0, 0, 1};
  std::array<std::array<float, 4>, kMaxInterStageLocations> outputs{};
  const BindingTable* bindings = nullptr;
  // Output l as one 16-byte store. The vertex stage copies each output out with a 16-byte load,
  // which cannot take the four 4-byte stores GCC makes of `outputs[l] = {x, y, z, w}`
  // forwarded: the load then waits for them to reach the cache, once per output and vertex.
  void setOutput(uint32_t l, float x, float y, float z, float w) {
    const VectorOf<float, 4>::type v = {x, y, z, w};
    std::memcpy(outputs[l].data(), &v, sizeof v);
  }
  void setPosition(float x, float y, float z, float w) { position = {x, y, z, w}; }
};

// N vertices shaded at once, lane l being one vertex (EntryPoint::vertexSimd): the same fields as
// VertexInvocation, one lane each.
template <int N>
struct VertexLanes {
  static constexpr int kLanes = N;
  uint32_t vertexIndex[N] = {}, instanceIndex[N] = {};
  F32<N> attributes[kMaxVertexAttributes][4];
  F32<N> position[4];
  F32<N> outputs[kMaxInterStageLocations][4];
  const BindingTable* bindings = nullptr;
  void setOutput(uint32_t l, const F32<N>& x, const F32<N>& y, const F32<N>& z, const F32<N>& w) {
    outputs[l][0] = x, outputs[l][1] = y, outputs[l][2] = z, outputs[l][3] = w;
  }
  void setPosition(const F32<N>& x, const F32<N>& y, const F32<N>& z, const F32<N>& w) {
    position[0] = x, position[1] = y, position[2] = z, position[3] = w;
  }
};

// Each lane's coarse derivatives of one @location input (EntryPoint::derivativeInput), taken
// over the lane's own quad before the lanes were packed (EntryPoint::packsLanes).
template <int N>
struct InputDerivatives {
  F32<N> ddx[4], ddy[4];
};

// A batch of N fragment lanes, in 2x2 quads (lane order per quad: (0,0) (1,0) (0,1) (1,1)), or,
// for an entry point that allows it (EntryPoint::packsLanes), N covered fragments of any quads
// of one draw and one facing, with no helper lanes (inputDerivatives set). N = 64
// (kBlockLanes): an 8x8-pixel block of one triangle (EntryPoint::fragmentBlock).
template <int N>
struct FragmentInvocation {
  static constexpr int kLanes = N;
  F32<N> position[4];                        // @builtin(position): x+0.5, y+0.5, z, 1/w
  F32<N> inputs[kMaxInterStageLocations][4]; // interpolated @location inputs
  bool frontFacing = true;                   // one facing per batch
  uint32_t primitiveIndex[N / 4] = {};   // per quad: a batch may hold several triangles of one draw
  LaneMaskOf<N> helperMask = 0;          // lanes that only feed derivatives
  LaneMaskOf<N> activeMask = 0;          // lanes with real or helper work
  F32<N> color[kMaxColorAttachments][4]; // @location(i) outputs
  F32<N> fragDepth;                      // written only if the entry point says so
  LaneMaskOf<N> discardMask = 0;         // lanes that executed `discard`
  const BindingTable* bindings = nullptr;
  // Packed lanes only: the derivatives of EntryPoint::derivativeInput (null for quads, whose
  // derivatives come from their lanes; see wgsl::dpdxInput).
  const InputDerivatives<N>* inputDerivatives = nullptr;
};

using VertexEntryFn = void (*)(VertexInvocation&);
using VertexEntrySimdFn = void (*)(VertexLanes<16>&);
using FragmentEntryRefFn = void (*)(FragmentInvocation<4>&);
using FragmentEntrySimdFn = void (*)(FragmentInvocation<16>&);
// The lanes of a block invocation: the 16 quads of an 8x8-pixel block, in rows of four quads
// (lane 16 r + 4 q + 2 y + x is pixel (2 q + x, 2 r + y) of the block).
constexpr int kBlockLanes = 64;
using FragmentEntryBlockFn = void (*)(FragmentInvocation<kBlockLanes>&);

struct EntryPoint {
  std::string name;
  ShaderStageKind stage = ShaderStageKind::Vertex;
  std::vector<BindingReflection> bindings;
  std::vector<TextureSamplerPair> textureSamplerPairs;
  std::vector<StageVariable> inputs;  // vertex: @location attributes; fragment: inter-stage
  std::vector<StageVariable> outputs; // vertex: inter-stage; fragment: colour targets
  bool writesFragDepth = false;
  bool usesDiscard = false;
  // The rasterizer may shade this fragment entry point's covered fragments packed 16 to a batch,
  // from any quads, with no helper lanes. Only for an entry point that reads no per-quad value
  // (primitive_index) and takes no derivative except those of one input, derivativeInput, read
  // through wgsl::dpdxInput / dpdyInput (as textureSample at that input's value does): helper
  // lanes exist only for derivatives, and these are taken over the quads before packing, so
  // every result is the same as shading the quads.
  bool packsLanes = false;
  int derivativeInput = -1; // the @location whose derivatives are taken; -1: none
  VertexEntryFn vertex = nullptr;
  // Optional: the same vertex shader over 16 vertices (runVertexSimd), which the SIMD path of
  // the vertex stage runs where it is set; `vertex` stays the reference.
  VertexEntrySimdFn vertexSimd = nullptr;
  FragmentEntryRefFn fragmentRef = nullptr;
  FragmentEntrySimdFn fragmentSimd = nullptr;
  // Optional: the SIMD path over a whole 8x8 block (runFragmentBlock), which the tile kernel
  // runs for a block of one triangle covering every pixel, where the merge writes the output as
  // is (DrawData::MergePlan::wholeBlocks); the per-batch work around the shader, and each
  // texture call's, is then done once for 64 lanes instead of four times for 16 (the 1080p
  // full-screen pass: 0.75 of the time; the tone map 3.4 ms against 5.4; four 16-lane calls
  // from the same block code kept only about 60% of those gains). Only for an entry point whose
  // lanes are independent of any mask (no discard, select or comparison mask, whose LaneMask
  // holds 32 lanes: lanes.hpp asserts it): each lane's result is then the one a batch of 16
  // gives it.
  FragmentEntryBlockFn fragmentBlock = nullptr;
};

// The SIMD path of a shader, compiled once per ISA (AVX-512, AVX2, baseline x86-64) and chosen at
// load time by the CPU (GCC/Clang function multi-versioning). `flatten` inlines the shader body
// and its lane arithmetic into each clone, so every clone is vectorised for its own ISA. With FP
// contraction off, all clones and the scalar reference round identically.
// Clang (the fuzzing build) rejects flatten next to target_clones and does not inline into
// clones through a helper, so it gets one baseline copy; GCC builds every clone.
#if defined(__clang__)
template <class Shader>
void runFragmentSimd(FragmentInvocation<16>& f) {
  Shader::template run<16>(f);
}
#else
template <class Shader>
[[gnu::target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default"), gnu::flatten]] void
runFragmentSimd(FragmentInvocation<16>& f) {
  Shader::template run<16>(f);
}
#endif
// The block form of a shader (EntryPoint::fragmentBlock), compiled per ISA as runFragmentSimd.
#if defined(__clang__)
template <class Shader>
void runFragmentBlock(FragmentInvocation<kBlockLanes>& f) {
  Shader::template run<kBlockLanes>(f);
}
#else
template <class Shader>
[[gnu::target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default"), gnu::flatten]] void
runFragmentBlock(FragmentInvocation<kBlockLanes>& f) {
  Shader::template run<kBlockLanes>(f);
}
#endif

// The 16-lane form of a vertex shader struct with `template <class T, class Invocation> static
// void run(Invocation&)` (T: float for VertexInvocation, F32<N> for VertexLanes<N>), compiled
// per ISA as runFragmentSimd is.
#if defined(__clang__)
template <class Shader>
void runVertexSimd(VertexLanes<16>& v) {
  Shader::template run<F32<16>>(v);
}
#else
template <class Shader>
[[gnu::target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default"), gnu::flatten]] void
runVertexSimd(VertexLanes<16>& v) {
  Shader::template run<F32<16>>(v);
}
#endif

// Builds a fragment entry point from a shader struct with `template <int N> static void run(
// FragmentInvocation<N>&)`: one source, instantiated as the reference and the SIMD path.
template <class Shader>
EntryPoint fragmentEntry(std::string name) {
  EntryPoint e;
  e.name = std::move(name);
  e.stage = ShaderStageKind::Fragment;
  e.fragmentRef = &Shader::template run<4>;
  e.fragmentSimd = &runFragmentSimd<Shader>;
  return e;
}
// fragmentEntry with the block form too (EntryPoint::fragmentBlock says which shaders may).
template <class Shader>
EntryPoint blockFragmentEntry(std::string name) {
  EntryPoint e = fragmentEntry<Shader>(std::move(name));
  e.fragmentBlock = &runFragmentBlock<Shader>;
  return e;
}

// The instruction set the multi-versioned kernels run with on this CPU ("avx512", "avx2" or
// "baseline"), for --stats and the benchmark reports.
inline const char* simdIsaName() {
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
      __builtin_cpu_supports("avx512vl"))
    return "avx512";
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return "avx2";
  return "baseline";
}

struct ShaderModuleDescriptor {
  std::string label;
  std::string wgslFile; // file in shading/wgsl/ holding the WGSL this module ports
  std::vector<EntryPoint> entryPoints;
};

class ShaderModule {
public:
  const std::string& label() const { return desc_.label; }
  const std::string& wgslFile() const { return desc_.wgslFile; }
  const EntryPoint* find(const std::string& name, ShaderStageKind stage) const;
  const std::vector<EntryPoint>& entryPoints() const { return desc_.entryPoints; }
  bool valid() const { return valid_; }

private:
  friend class Device;
  ShaderModuleDescriptor desc_;
  bool valid_ = true;
};

} // namespace tessera
