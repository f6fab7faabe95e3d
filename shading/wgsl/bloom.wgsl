// Bloom: threshold + downsample chain + upsample chain + composite, every step a full-screen pass.
// Ported in shading/shaders/effects.cpp.

struct FullscreenOut {
  @builtin(position) clip: vec4f,
  @location(0) uv: vec2f,
};

@vertex fn vs_fullscreen(@builtin(vertex_index) vi: u32) -> FullscreenOut {
  let x = f32((vi << 1u) & 2u) * 2.0 - 1.0;
  let y = f32(vi & 2u) * 2.0 - 1.0;
  var o: FullscreenOut;
  o.clip = vec4f(x, y, 0.0, 1.0);
  o.uv = vec2f(x * 0.5 + 0.5, 0.5 - y * 0.5);
  return o;
}

struct Bloom {
  threshold: f32,
  intensity: f32,
  texelX: f32,  // 1 / input width
  texelY: f32,  // 1 / input height
};

@group(0) @binding(0) var inputTex: texture_2d<f32>;
@group(0) @binding(1) var inputSampler: sampler;
@group(0) @binding(2) var<uniform> params: Bloom;
@group(0) @binding(3) var secondTex: texture_2d<f32>;

fn finite(c: vec3f) -> vec3f {
  let n = select(c, vec3f(0.0), c != c);
  return clamp(n, vec3f(0.0), vec3f(65504.0));
}

// Four bilinear taps at the corners of the output texel: a 4x4 box over the input.
fn box4(uv: vec2f) -> vec3f {
  let o = vec2f(params.texelX, params.texelY);
  var c = finite(textureSampleLevel(inputTex, inputSampler, uv + vec2f(-o.x, -o.y), 0.0).rgb);
  c += finite(textureSampleLevel(inputTex, inputSampler, uv + vec2f(o.x, -o.y), 0.0).rgb);
  c += finite(textureSampleLevel(inputTex, inputSampler, uv + vec2f(-o.x, o.y), 0.0).rgb);
  c += finite(textureSampleLevel(inputTex, inputSampler, uv + vec2f(o.x, o.y), 0.0).rgb);
  return c * 0.25;
}

@fragment fn fs_bloom_prefilter(in: FullscreenOut) -> @location(0) vec4f {
  let c = box4(in.uv);
  return vec4f(max(c - vec3f(params.threshold), vec3f(0.0)), 1.0);
}

@fragment fn fs_bloom_down(in: FullscreenOut) -> @location(0) vec4f {
  return vec4f(box4(in.uv), 1.0);
}

@fragment fn fs_bloom_up(in: FullscreenOut) -> @location(0) vec4f {
  let here = textureSampleLevel(inputTex, inputSampler, in.uv, 0.0).rgb;
  let coarse = textureSampleLevel(secondTex, inputSampler, in.uv, 0.0).rgb;
  return vec4f(finite(here + coarse), 1.0);
}

@fragment fn fs_bloom_composite(in: FullscreenOut) -> @location(0) vec4f {
  let base = textureSampleLevel(inputTex, inputSampler, in.uv, 0.0);
  let bloom = textureSampleLevel(secondTex, inputSampler, in.uv, 0.0).rgb;
  return vec4f(finite(base.rgb + bloom * params.intensity), base.a);
}
