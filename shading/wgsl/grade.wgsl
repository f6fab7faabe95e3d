// Colour grading after tone mapping: lift/gamma/gain, saturation, contrast.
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

struct Grade {
  lift: vec4f,      // rgb
  gamma: vec4f,     // rgb
  gain: vec4f,      // rgb
  contrast: f32,
  saturation: f32,
};

// Read with textureLoad at the fragment's own pixel, as tonemap.wgsl: same-size input and output.
@group(0) @binding(0) var inputTex: texture_2d<f32>;
@group(0) @binding(2) var<uniform> params: Grade;

fn grade(cIn: vec3f) -> vec3f {
  var c = max(cIn, vec3f(0.0));
  c = params.gain.rgb * (c + params.lift.rgb * (vec3f(1.0) - c));
  c = pow(max(c, vec3f(0.0)), vec3f(1.0) / max(params.gamma.rgb, vec3f(1e-4)));
  let luma = dot(c, vec3f(0.2126, 0.7152, 0.0722));
  c = mix(vec3f(luma), c, params.saturation);
  c = (c - vec3f(0.5)) * params.contrast + vec3f(0.5);
  return max(c, vec3f(0.0));
}

@fragment fn fs_grade(@builtin(position) clip: vec4f) -> @location(0) vec4f {
  let c = textureLoad(inputTex, vec2i(clip.xy), 0);
  return vec4f(grade(c.rgb), c.a);
}
