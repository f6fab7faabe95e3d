// PBR material: glTF 2.0 metallic-roughness BRDF (Appendix B). Ported to C++ in
// shading/shaders/pbr.cpp and shading/brdf.hpp, function by function.

struct Light {
  positionType: vec4f,    // xyz position, w: 0 directional, 1 point, 2 spot
  directionRange: vec4f,  // xyz direction, w range (0 = infinite)
  colorIntensity: vec4f,  // rgb colour, w intensity
  cone: vec4f,            // x cos(inner), y cos(outer)
};

struct Frame {
  viewProj: mat4x4f,
  view: mat4x4f,
  cameraPos: vec4f,
  ambient: vec4f,         // rgb ambient, w light count
  lights: array<Light, 4>,
};

struct Material {
  baseColorFactor: vec4f,
  emissive: vec4f,
  metallic: f32,
  roughness: f32,
  normalScale: f32,
  occlusionStrength: f32,
};

struct Object {
  model: mat4x4f,
  normalMatrix: mat4x4f,
};

@group(0) @binding(0) var<uniform> frame: Frame;
@group(0) @binding(1) var<uniform> material: Material;
@group(0) @binding(2) var albedoTex: texture_2d<f32>;
@group(0) @binding(3) var normalTex: texture_2d<f32>;
@group(0) @binding(4) var mrTex: texture_2d<f32>;
@group(0) @binding(5) var samp: sampler;
@group(1) @binding(0) var<uniform> object: Object;

const PI = 3.14159265358979;
const MIN_ALPHA = 1.0e-3;

struct VertexIn {
  @location(0) position: vec3f,
  @location(1) normal: vec3f,
  @location(2) uv: vec2f,
  @location(3) tangent: vec4f,
};

struct VertexOut {
  @builtin(position) clip: vec4f,
  @location(0) worldPos: vec3f,
  @location(1) normal: vec3f,
  @location(2) uv: vec2f,
  @location(3) tangent: vec4f,
};

@vertex fn vs_main(v: VertexIn) -> VertexOut {
  var o: VertexOut;
  let world = object.model * vec4f(v.position, 1.0);
  o.clip = frame.viewProj * world;
  o.worldPos = world.xyz;
  o.normal = (object.normalMatrix * vec4f(v.normal, 0.0)).xyz;
  o.uv = v.uv;
  o.tangent = vec4f((object.model * vec4f(v.tangent.xyz, 0.0)).xyz, v.tangent.w);
  return o;
}

fn heaviside(x: f32) -> f32 { return select(0.0, 1.0, x > 0.0); }

fn distributionGGX(NdotH: f32, alpha: f32) -> f32 {
  let a2 = alpha * alpha;
  // (N.H)^2 (a2 - 1) + 1 without cancellation at the peak (see shading/brdf.hpp).
  let f = (1.0 - NdotH) * (1.0 + NdotH) + NdotH * NdotH * a2;
  return a2 * heaviside(NdotH) / (PI * f * f);
}

fn visibilitySmithGGXCorrelated(NdotL: f32, NdotV: f32, HdotL: f32, HdotV: f32, alpha: f32) -> f32 {
  let a2 = alpha * alpha;
  let vl = abs(NdotL) + sqrt(a2 + (1.0 - a2) * NdotL * NdotL);
  let vv = abs(NdotV) + sqrt(a2 + (1.0 - a2) * NdotV * NdotV);
  return heaviside(HdotL) / vl * heaviside(HdotV) / vv;
}

fn fresnelWeight(VdotH: f32) -> f32 {
  let m = 1.0 - abs(VdotH);
  let m2 = m * m;
  return m2 * m2 * m;
}

fn gltfBrdf(baseColor: vec3f, metallic: f32, roughness: f32, NdotL: f32, NdotV: f32, NdotH: f32,
            HdotL: f32, HdotV: f32) -> vec3f {
  let alpha = max(roughness * roughness, MIN_ALPHA);
  let specular = distributionGGX(NdotH, alpha) * visibilitySmithGGXCorrelated(NdotL, NdotV, HdotL, HdotV, alpha);
  let diffuse = baseColor * (1.0 / PI);
  let fw = fresnelWeight(HdotV);
  let dielectric = mix(diffuse, vec3f(specular), 0.04 + 0.96 * fw);
  let metal = vec3f(specular) * (baseColor + (vec3f(1.0) - baseColor) * fw);
  return mix(dielectric, metal, metallic);
}

fn light_radiance(light: Light, worldPos: vec3f, L: ptr<function, vec3f>) -> vec3f {
  let color = light.colorIntensity.xyz * light.colorIntensity.w;
  if (light.positionType.w == 0.0) {
    *L = normalize(-light.directionRange.xyz);
    return color;
  }
  let toLight = light.positionType.xyz - worldPos;
  let dist2 = max(dot(toLight, toLight), 1e-8);
  *L = toLight * inverseSqrt(dist2);
  var attenuation = 1.0 / dist2;
  if (light.directionRange.w > 0.0) {
    let r = dist2 / (light.directionRange.w * light.directionRange.w);
    let win = clamp(1.0 - r * r, 0.0, 1.0);
    attenuation = attenuation * win * win;
  }
  if (light.positionType.w == 2.0) {
    let cd = dot(normalize(light.directionRange.xyz), -(*L));
    attenuation = attenuation * smoothstep(light.cone.y, light.cone.x, cd);
  }
  return color * attenuation;
}

fn shade_lights(baseColor: vec3f, metallic: f32, roughness: f32, N: vec3f, V: vec3f, worldPos: vec3f) -> vec3f {
  var color = vec3f(0.0);
  let NdotV = dot(N, V);
  let count = i32(frame.ambient.w);
  for (var i = 0; i < count && i < 4; i++) {
    var L: vec3f;
    let radiance = light_radiance(frame.lights[i], worldPos, &L);
    var H = L + V;
    H = H * inverseSqrt(max(dot(H, H), 1e-20));
    let NdotL = dot(N, L);
    let brdf = gltfBrdf(baseColor, metallic, roughness, NdotL, NdotV, dot(N, H), dot(H, L), dot(H, V));
    color += brdf * radiance * max(NdotL, 0.0);
  }
  return color;
}

fn perturb_normal(nGeom: vec3f, tangent: vec4f, texel: vec3f, scale: f32) -> vec3f {
  let nlen2 = dot(nGeom, nGeom);
  let n = nGeom * inverseSqrt(max(nlen2, 1e-20));
  var t = tangent.xyz - n * dot(n, tangent.xyz);
  let tlen2 = dot(t, t);
  t = t * inverseSqrt(max(tlen2, 1e-20));
  let b = cross(n, t) * tangent.w;
  var m = texel * 2.0 - vec3f(1.0);
  m = vec3f(m.x * scale, m.y * scale, m.z);
  let p = t * m.x + b * m.y + n * m.z;
  let plen2 = dot(p, p);
  let pn = p * inverseSqrt(max(plen2, 1e-20));
  let fallback = select(vec3f(0.0, 0.0, 1.0), n, nlen2 > 1e-20);
  return select(fallback, pn, tlen2 > 1e-12 && plen2 > 1e-12 && nlen2 > 1e-20);
}

@fragment fn fs_main(in: VertexOut, @builtin(front_facing) front: bool) -> @location(0) vec4f {
  let albedo = textureSample(albedoTex, samp, in.uv);
  let nTexel = textureSample(normalTex, samp, in.uv);
  let mr = textureSample(mrTex, samp, in.uv);
  let nGeom = select(-in.normal, in.normal, front);
  let baseColor = albedo.rgb * material.baseColorFactor.rgb;
  let alpha = albedo.a * material.baseColorFactor.a;
  let roughness = clamp(mr.g * material.roughness, 0.0, 1.0);
  let metallic = clamp(mr.b * material.metallic, 0.0, 1.0);
  let occlusion = 1.0 + material.occlusionStrength * (mr.r - 1.0);
  let N = perturb_normal(nGeom, in.tangent, nTexel.xyz, material.normalScale);
  let toCam = frame.cameraPos.xyz - in.worldPos;
  let V = toCam * inverseSqrt(max(dot(toCam, toCam), 1e-20));
  var color = shade_lights(baseColor, metallic, roughness, N, V, in.worldPos);
  color += frame.ambient.rgb * baseColor * occlusion;
  color += material.emissive.rgb;
  return vec4f(color, alpha);
}

// ---- G-buffer (when SSAO or SSR asks for one) ----------------------------------------------

struct GBufferOut {
  @location(0) normal: vec4f,    // view-space normal (rgba16float)
  @location(1) albedo: vec4f,    // base colour (rgba8unorm-srgb)
  @location(2) material: vec4f,  // occlusion, roughness, metallic (rgba8unorm)
  @location(3) emissive: vec4f,  // emissive (rgba16float)
};

@fragment fn fs_gbuffer(in: VertexOut, @builtin(front_facing) front: bool) -> GBufferOut {
  let albedo = textureSample(albedoTex, samp, in.uv);
  let nTexel = textureSample(normalTex, samp, in.uv);
  let mr = textureSample(mrTex, samp, in.uv);
  let nGeom = select(-in.normal, in.normal, front);
  let N = perturb_normal(nGeom, in.tangent, nTexel.xyz, material.normalScale);
  var o: GBufferOut;
  o.normal = vec4f(normalize((frame.view * vec4f(N, 0.0)).xyz), 1.0);
  o.albedo = vec4f(albedo.rgb * material.baseColorFactor.rgb, 1.0);
  let occlusion = 1.0 + material.occlusionStrength * (mr.r - 1.0);
  o.material = vec4f(occlusion, clamp(mr.g * material.roughness, 0.0, 1.0), clamp(mr.b * material.metallic, 0.0, 1.0), 1.0);
  o.emissive = vec4f(material.emissive.rgb, 1.0);
  return o;
}

// ---- Deferred lighting: a full-screen pass over the G-buffer -------------------------------

struct Deferred {
  invViewProj: mat4x4f,
  invView: mat4x4f,
  width: f32,
  height: f32,
  useAo: f32,
};

@group(2) @binding(0) var gNormal: texture_2d<f32>;
@group(2) @binding(1) var gAlbedo: texture_2d<f32>;
@group(2) @binding(2) var gMaterial: texture_2d<f32>;
@group(2) @binding(3) var gEmissive: texture_2d<f32>;
@group(2) @binding(4) var gDepth: texture_depth_2d;
@group(2) @binding(5) var gAo: texture_2d<f32>;
@group(2) @binding(6) var<uniform> deferred: Deferred;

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

@fragment fn fs_deferred(in: FullscreenOut) -> @location(0) vec4f {
  let pix = vec2i(in.clip.xy);
  let depth = textureLoad(gDepth, pix, 0);
  if (depth >= 1.0) { return vec4f(0.0, 0.0, 0.0, 1.0); }   // sky: the clear colour
  let ndc = vec4f(in.uv.x * 2.0 - 1.0, 1.0 - in.uv.y * 2.0, depth, 1.0);
  let wh = deferred.invViewProj * ndc;
  let worldPos = wh.xyz / wh.w;
  let nView = textureLoad(gNormal, pix, 0).xyz;
  let N = normalize((deferred.invView * vec4f(nView, 0.0)).xyz);
  let baseColor = textureLoad(gAlbedo, pix, 0).rgb;
  let m = textureLoad(gMaterial, pix, 0);
  let toCam = frame.cameraPos.xyz - worldPos;
  let V = toCam * inverseSqrt(max(dot(toCam, toCam), 1e-20));
  var color = shade_lights(baseColor, m.b, m.g, N, V, worldPos);
  let ao = select(1.0, textureLoad(gAo, pix, 0).r, deferred.useAo > 0.5);
  color += frame.ambient.rgb * baseColor * m.r * ao;   // AO multiplies the ambient term only
  color += textureLoad(gEmissive, pix, 0).rgb;
  return vec4f(color, 1.0);
}
