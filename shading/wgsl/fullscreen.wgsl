// Full-screen pass: no vertex buffer, draw(3), one oversized triangle built from vertex_index.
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
  o.uv = vec2f(x * 0.5 + 0.5, 0.5 - y * 0.5); // clip space is Y-up, textures Y-down
  return o;
}

@group(0) @binding(0) var inputTex: texture_2d<f32>;
@group(0) @binding(1) var inputSampler: sampler;

@fragment fn fs_blit(in: FullscreenOut) -> @location(0) vec4f {
  return textureSample(inputTex, inputSampler, in.uv);
}
