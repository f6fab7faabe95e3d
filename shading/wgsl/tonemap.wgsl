// Tone mapping: exposure, then ACES fit (Narkowicz 2015), Khronos PBR Neutral, or none.
// Ported in shading/shaders/post.cpp.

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

struct ToneMap {
  exposure: f32,
  op: u32,   // 0 none, 1 ACES fit, 2 Khronos PBR Neutral
};

// Read with textureLoad at the fragment's own pixel: the input has the output's size, so each
// pixel needs exactly its texel (no sampler, and no uv to interpolate).
@group(0) @binding(0) var inputTex: texture_2d<f32>;
@group(0) @binding(2) var<uniform> params: ToneMap;

fn sanitize(c: vec3f) -> vec3f {
  // NaN -> 0, +Inf -> largest half float: output stays finite.
  let n = select(c, vec3f(0.0), c != c);
  return clamp(n, vec3f(0.0), vec3f(65504.0));
}

fn acesFit(x: vec3f) -> vec3f {
  return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), vec3f(0.0), vec3f(1.0));
}

fn pbrNeutral(cIn: vec3f) -> vec3f {
  let startCompression = 0.8 - 0.04;
  let desaturation = 0.15;
  var c = cIn;
  let x = min(c.r, min(c.g, c.b));
  let offset = select(0.04, x - 6.25 * x * x, x < 0.08);
  c -= offset;
  let peak = max(c.r, max(c.g, c.b));
  if (peak < startCompression) { return c; }
  let d = 1.0 - startCompression;
  let newPeak = 1.0 - d * d / (peak + d - startCompression);
  c *= newPeak / peak;
  let g = 1.0 - 1.0 / (desaturation * (peak - newPeak) + 1.0);
  return mix(c, vec3f(newPeak), g);
}

@fragment fn fs_tonemap(@builtin(position) clip: vec4f) -> @location(0) vec4f {
  let hdr = sanitize(textureLoad(inputTex, vec2i(clip.xy), 0).rgb) * params.exposure;
  var rgb = hdr;
  if (params.op == 1u) { rgb = acesFit(hdr); }
  if (params.op == 2u) { rgb = pbrNeutral(hdr); }
  return vec4f(rgb, 1.0);
}
