// Shaders of the rasterizer tests and the focused conformance cases. Ported in
// shading/shaders/test_shaders.cpp (the same entry-point names; its fs_sample_depth, a deliberate
// misuse for the validation tests, has no WGSL counterpart since Tint rejects it as WebGPU does).

struct ColorIn {
  @location(0) position: vec4f,
  @location(1) color: vec4f,
};

struct ColorOut {
  @builtin(position) clip: vec4f,
  @location(0) color: vec4f,
};

struct FlatOut {
  @builtin(position) clip: vec4f,
  @location(0) @interpolate(flat) color: vec4f,
};

struct LinearOut {
  @builtin(position) clip: vec4f,
  @location(0) @interpolate(linear) color: vec4f,
};

@vertex fn vs_color(v: ColorIn) -> ColorOut {
  return ColorOut(v.position, v.color);
}

@vertex fn vs_color_flat(v: ColorIn) -> FlatOut {
  return FlatOut(v.position, v.color);
}

@vertex fn vs_color_linear(v: ColorIn) -> LinearOut {
  return LinearOut(v.position, v.color);
}

@vertex fn vs_color_instanced(v: ColorIn, @location(2) offset: vec4f) -> ColorOut {
  return ColorOut(v.position + offset, v.color);
}

struct FullscreenOut {
  @builtin(position) clip: vec4f,
  @location(0) uv: vec2f,
};

@vertex fn vs_fullscreen(@builtin(vertex_index) vi: u32) -> FullscreenOut {
  let x = f32((vi << 1u) & 2u) * 2.0 - 1.0;
  let y = f32(vi & 2u) * 2.0 - 1.0;
  return FullscreenOut(vec4f(x, y, 0.0, 1.0), vec2f(x * 0.5 + 0.5, 0.5 - y * 0.5));
}

@fragment fn fs_color(in: ColorOut) -> @location(0) vec4f {
  return in.color;
}

@fragment fn fs_color_flat(in: FlatOut) -> @location(0) vec4f {
  return in.color;
}

@fragment fn fs_color_linear(in: LinearOut) -> @location(0) vec4f {
  return in.color;
}

@fragment fn fs_discard(in: ColorOut) -> @location(0) vec4f {
  if (in.color.a < 0.5) {
    discard;
  }
  return in.color;
}

struct DepthOut {
  @location(0) color: vec4f,
  @builtin(frag_depth) depth: f32,
};

@fragment fn fs_depth(in: ColorOut) -> DepthOut {
  return DepthOut(in.color, in.color.a);
}

@fragment fn fs_front(@builtin(front_facing) front: bool) -> @location(0) vec4f {
  return select(vec4f(0.0, 0.0, 1.0, 1.0), vec4f(1.0, 0.0, 0.0, 1.0), front);
}

@fragment fn fs_ones() -> @location(0) vec4f {
  return vec4f(1.0);
}

@group(0) @binding(0) var colorTex: texture_2d<f32>;
@group(0) @binding(1) var colorSampler: sampler;

@fragment fn fs_sample_texture(in: ColorOut) -> @location(0) vec4f {
  return textureSample(colorTex, colorSampler, in.color.xy);
}

@group(0) @binding(0) var loadTex: texture_2d<f32>;

// textureLoad at the texel colour.xy selects (for unfilterable formats such as r32float).
@fragment fn fs_load_texture(in: ColorOut) -> @location(0) vec4f {
  let size = vec2f(textureDimensions(loadTex));
  let texel = vec2i(clamp(in.color.xy * size, vec2f(0.0), size - vec2f(1.0)));
  return textureLoad(loadTex, texel, 0);
}
