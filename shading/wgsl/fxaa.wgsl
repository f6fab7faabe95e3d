// FXAA in the style of Lottes' FXAA 3.11 "console" variant: luma edge detection on the 3x3
// neighbourhood, a blur along the edge direction, and a range check that falls back to the
// two-tap result. Ported in shading/shaders/effects.cpp.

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

struct Fxaa {
  texelX: f32,
  texelY: f32,
};

@group(0) @binding(0) var inputTex: texture_2d<f32>;
@group(0) @binding(1) var inputSampler: sampler;
@group(0) @binding(2) var<uniform> params: Fxaa;

const EDGE_THRESHOLD_MIN = 0.0312;
const EDGE_THRESHOLD = 0.125;
const SPAN_MAX = 8.0;
const REDUCE_MUL = 0.125;
const REDUCE_MIN = 0.0078125;

fn luma(c: vec3f) -> f32 { return dot(c, vec3f(0.299, 0.587, 0.114)); }

fn tap(uv: vec2f) -> vec3f { return textureSampleLevel(inputTex, inputSampler, uv, 0.0).rgb; }

@fragment fn fs_fxaa(in: FullscreenOut) -> @location(0) vec4f {
  let t = vec2f(params.texelX, params.texelY);
  let center = textureSampleLevel(inputTex, inputSampler, in.uv, 0.0);
  let lM = luma(center.rgb);
  let lNW = luma(tap(in.uv + vec2f(-t.x, -t.y)));
  let lNE = luma(tap(in.uv + vec2f(t.x, -t.y)));
  let lSW = luma(tap(in.uv + vec2f(-t.x, t.y)));
  let lSE = luma(tap(in.uv + vec2f(t.x, t.y)));
  let lMin = min(lM, min(min(lNW, lNE), min(lSW, lSE)));
  let lMax = max(lM, max(max(lNW, lNE), max(lSW, lSE)));
  if (lMax - lMin < max(EDGE_THRESHOLD_MIN, lMax * EDGE_THRESHOLD)) {
    return center;
  }
  var dir = vec2f(-((lNW + lNE) - (lSW + lSE)), (lNW + lSW) - (lNE + lSE));
  let reduce = max((lNW + lNE + lSW + lSE) * 0.25 * REDUCE_MUL, REDUCE_MIN);
  let rcpMin = 1.0 / (min(abs(dir.x), abs(dir.y)) + reduce);
  dir = clamp(dir * rcpMin, vec2f(-SPAN_MAX), vec2f(SPAN_MAX)) * t;
  let a = 0.5 * (tap(in.uv + dir * (1.0 / 3.0 - 0.5)) + tap(in.uv + dir * (2.0 / 3.0 - 0.5)));
  let b = a * 0.5 + 0.25 * (tap(in.uv + dir * -0.5) + tap(in.uv + dir * 0.5));
  let lB = luma(b);
  if (lB < lMin || lB > lMax) {
    return vec4f(a, center.a);
  }
  return vec4f(b, center.a);
}
