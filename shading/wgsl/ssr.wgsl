// Screen-space reflections: from the view position rebuilt from depth, march the reflected view
// ray through the depth buffer in view space; fade by roughness, ray length and screen edges;
// add the hit's lit colour. Ported in shading/shaders/screen_space.cpp.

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

struct Ssr {
  projection: mat4x4f,
  inverseProjection: mat4x4f,
  steps: u32,
  thickness: f32,
  maxDistance: f32,
  width: f32,
  height: f32,
};

@group(0) @binding(0) var litTex: texture_2d<f32>;
@group(0) @binding(1) var depthTex: texture_depth_2d;
@group(0) @binding(2) var normalTex: texture_2d<f32>;
@group(0) @binding(3) var materialTex: texture_2d<f32>;
@group(0) @binding(4) var<uniform> params: Ssr;

fn view_position(uv: vec2f, depth: f32) -> vec3f {
  let ndc = vec4f(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, depth, 1.0);
  let v = params.inverseProjection * ndc;
  return v.xyz / v.w;
}

fn edge_fade(uv: vec2f) -> f32 {
  let d = min(min(uv.x, 1.0 - uv.x), min(uv.y, 1.0 - uv.y));
  return smoothstep(0.0, 0.1, d);
}

@fragment fn fs_ssr(in: FullscreenOut) -> @location(0) vec4f {
  let pix = vec2i(in.clip.xy);
  let lit = textureLoad(litTex, pix, 0);
  let depth = textureLoad(depthTex, pix, 0);
  if (depth >= 1.0) { return lit; }
  let m = textureLoad(materialTex, pix, 0);
  let roughness = m.g;
  let reflectance = mix(0.04, 1.0, m.b);
  let gloss = 1.0 - roughness;
  if (gloss <= 0.0) { return lit; }
  let P = view_position(in.uv, depth);
  let N = normalize(textureLoad(normalTex, pix, 0).xyz);
  let V = normalize(P);
  let R = reflect(V, N);
  let size = vec2f(params.width, params.height);
  let stepLen = params.maxDistance / f32(max(params.steps, 1u));
  for (var i = 1u; i <= params.steps; i++) {
    let s = P + R * (stepLen * f32(i));
    let c = params.projection * vec4f(s, 1.0);
    if (c.w <= 0.0) { break; }                         // behind the camera
    let ndc = c.xyz / c.w;
    let suv = vec2f(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5);
    if (any(suv < vec2f(0.0)) || any(suv >= vec2f(1.0))) { break; }  // left the screen
    let q = vec2i(suv * size);
    let sd = textureLoad(depthTex, q, 0);
    if (sd >= 1.0) { continue; }
    let sceneZ = view_position(suv, sd).z;
    let behind = sceneZ - s.z;                        // > 0: the ray passed behind the surface
    if (behind > 0.0 && behind < params.thickness) {
      let t = f32(i) / f32(params.steps);
      let fade = gloss * (1.0 - t) * edge_fade(suv) * reflectance;
      let hit = textureLoad(litTex, q, 0).rgb;
      return vec4f(lit.rgb + hit * fade, lit.a);
    }
  }
  return lit;
}
