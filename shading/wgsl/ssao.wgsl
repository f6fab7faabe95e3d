// SSAO as the WebGPU guide describes it: depth bound as texture_depth_2d and read with
// textureLoad, view position rebuilt from non-linear depth with the inverse projection, an
// N-sample hemisphere kernel oriented by the normal with a per-pixel random rotation, and a range
// check; then a depth-aware 4x4 blur. Ported in shading/shaders/screen_space.cpp.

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

struct Ssao {
  projection: mat4x4f,
  inverseProjection: mat4x4f,
  kernel: array<vec4f, 64>,
  radius: f32,
  bias: f32,
  sampleCount: u32,
  blurRadius: u32,
  width: f32,
  height: f32,
};

@group(0) @binding(0) var depthTex: texture_depth_2d;
@group(0) @binding(1) var normalTex: texture_2d<f32>;
@group(0) @binding(2) var<uniform> params: Ssao;
@group(0) @binding(3) var aoTex: texture_2d<f32>;

fn view_position(uv: vec2f, depth: f32) -> vec3f {
  let ndc = vec4f(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, depth, 1.0);
  let v = params.inverseProjection * ndc;
  return v.xyz / v.w;
}

// A per-pixel pseudo-random unit vector in the tangent plane (integer hash: no noise texture).
fn hash_rotation(pix: vec2u) -> vec3f {
  var h = pix.x * 1973u + pix.y * 9277u + 89173u;
  h = (h ^ (h >> 13u)) * 1274126177u;
  h = h ^ (h >> 16u);
  let angle = f32(h & 65535u) / 65536.0 * 6.28318530718;
  return vec3f(cos(angle), sin(angle), 0.0);
}

fn load_depth(pix: vec2i) -> f32 {
  let size = vec2i(i32(params.width), i32(params.height));
  return textureLoad(depthTex, clamp(pix, vec2i(0), size - vec2i(1)), 0);
}

@fragment fn fs_ssao(in: FullscreenOut) -> @location(0) vec4f {
  let pix = vec2i(in.clip.xy);
  let depth = textureLoad(depthTex, pix, 0);
  if (depth >= 1.0) { return vec4f(1.0); }                 // sky: unoccluded
  let P = view_position(in.uv, depth);
  let N = normalize(textureLoad(normalTex, pix, 0).xyz);
  let r = hash_rotation(vec2u(pix));
  let T = normalize(r - N * dot(r, N) + vec3f(1e-6, 0.0, 0.0));
  let B = cross(N, T);
  var occlusion = 0.0;
  for (var i = 0u; i < params.sampleCount; i++) {
    let k = params.kernel[i].xyz;
    let s = P + (T * k.x + B * k.y + N * k.z) * params.radius;
    let c = params.projection * vec4f(s, 1.0);
    if (c.w <= 0.0) { continue; }
    let ndc = c.xyz / c.w;
    let suv = vec2f(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5);
    if (any(suv < vec2f(0.0)) || any(suv >= vec2f(1.0))) { continue; } // off screen: unoccluded
    let sd = load_depth(vec2i(suv * vec2f(params.width, params.height)));
    if (sd >= 1.0) { continue; }
    let sceneZ = view_position(suv, sd).z;
    let rangeCheck = smoothstep(0.0, 1.0, params.radius / max(abs(P.z - sceneZ), 1e-6));
    occlusion += select(0.0, 1.0, sceneZ >= s.z + params.bias) * rangeCheck;
  }
  let ao = 1.0 - occlusion / f32(max(params.sampleCount, 1u));
  return vec4f(ao, ao, ao, 1.0);
}

@fragment fn fs_ssao_blur(in: FullscreenOut) -> @location(0) vec4f {
  let pix = vec2i(in.clip.xy);
  let depth = textureLoad(depthTex, pix, 0);
  if (depth >= 1.0) { return vec4f(1.0); }
  let zc = view_position(in.uv, depth).z;
  let size = vec2i(i32(params.width), i32(params.height));
  let r = i32(params.blurRadius);
  var sum = 0.0;
  var weight = 0.0;
  for (var y = -r; y < r; y++) {
    for (var x = -r; x < r; x++) {
      let q = clamp(pix + vec2i(x, y), vec2i(0), size - vec2i(1));
      let dq = textureLoad(depthTex, q, 0);
      let uvq = (vec2f(q) + vec2f(0.5)) / vec2f(params.width, params.height);
      let zq = view_position(uvq, dq).z;
      // Depth-aware: samples across a depth discontinuity (10% of the distance) are skipped.
      let w = select(0.0, 1.0, dq < 1.0 && abs(zq - zc) <= 0.1 * abs(zc));
      sum += textureLoad(aoTex, q, 0).r * w;
      weight += w;
    }
  }
  let ao = select(textureLoad(aoTex, pix, 0).r, sum / weight, weight > 0.0);
  return vec4f(ao, ao, ao, 1.0);
}
