// Tessera's JSON scene files (schema: docs/scene-format.md).
#include "scenes/demo_scenes.hpp"
#include "scenes/json_util.hpp"
#include "scenes/primitives.hpp"
#include "scenes/scene_loader.hpp"

#include <filesystem>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

namespace tessera {

using namespace jsonu;
using nlohmann::json;
namespace fs = std::filesystem;

void appendScene(Scene& dst, const Scene& src, const glm::mat4& transform) {
  int meshBase = int(dst.meshes.size()), texBase = int(dst.textures.size()),
      matBase = int(dst.materials.size());
  dst.meshes.insert(dst.meshes.end(), src.meshes.begin(), src.meshes.end());
  dst.textures.insert(dst.textures.end(), src.textures.begin(), src.textures.end());
  for (MaterialData m : src.materials) {
    for (int* t :
         {&m.baseColorTexture, &m.normalTexture, &m.metallicRoughnessTexture, &m.occlusionTexture})
      if (*t >= 0) *t += texBase;
    dst.materials.push_back(m);
  }
  for (Instance i : src.instances) {
    i.mesh += meshBase, i.material += matBase;
    i.transform = transform * i.transform;
    dst.instances.push_back(i);
  }
  for (LightData l : src.lights) {
    l.position = glm::vec3(transform * glm::vec4(l.position, 1.0f));
    l.direction = glm::normalize(glm::vec3(transform * glm::vec4(l.direction, 0.0f)));
    dst.lights.push_back(l);
  }
}

namespace {

glm::mat4 readTransform(const Ctx& c, const json& o, const std::string& p) {
  float t[3] = {0, 0, 0}, r[4] = {0, 0, 0, 1}, s[3] = {1, 1, 1};
  numbersOr(c, o, p, "translation", t, 3);
  numbersOr(c, o, p, "rotation", r, 4); // quaternion x, y, z, w (as glTF)
  if (const json* sc = optional(c, o, p, "scale")) {
    if (sc->is_number())
      s[0] = s[1] = s[2] = float(number(c, *sc, at(p, "scale")));
    else
      numbers(c, *sc, at(p, "scale"), s, 3);
  }
  glm::quat q(r[3], r[0], r[1], r[2]);
  float ql = glm::length(q);
  q = ql > 0 ? q / ql : glm::quat(1, 0, 0, 0);
  return glm::translate(glm::mat4(1.0f), {t[0], t[1], t[2]}) * glm::mat4_cast(q) *
         glm::scale(glm::mat4(1.0f), {s[0], s[1], s[2]});
}

MaterialData readMaterial(const Ctx& c, const json& m, const std::string& p) {
  object(c, m, p);
  MaterialData md;
  md.name = m.contains("name") && m["name"].is_string() ? m["name"].get<std::string>() : p;
  numbersOr(c, m, p, "baseColor", &md.baseColorFactor.x, 4);
  md.metallic = float(numberOr(c, m, p, "metallic", 0.0));
  md.roughness = float(numberOr(c, m, p, "roughness", 0.5));
  numbersOr(c, m, p, "emissive", &md.emissive.x, 3);
  md.sampler.addressModeU = md.sampler.addressModeV = AddressMode::Repeat;
  md.sampler.magFilter = md.sampler.minFilter = FilterMode::Linear;
  md.sampler.mipmapFilter = MipmapFilterMode::Linear;
  return md;
}

} // namespace

Scene loadSceneFile(const std::string& path, const LoadLimits& limits) {
  Ctx c{path};
  return loadSceneFileBytes(readFile(c, path, limits.maxFileBytes), path, limits);
}

Scene loadSceneFileBytesChecked(const std::string& bytes, const std::string& path,
                                const LoadLimits& limits);

Scene loadSceneFileBytes(const std::string& bytes, const std::string& path,
                         const LoadLimits& limits) {
  try {
    return loadSceneFileBytesChecked(bytes, path, limits);
  } catch (const nlohmann::json::exception& e) {
    throw LoadError(path + ": " + e.what()); // any JSON access the checks missed
  }
}

Scene loadSceneFileBytesChecked(const std::string& bytes, const std::string& path,
                                const LoadLimits& limits) {
  Ctx c{path};
  json doc = parse(c, bytes);
  object(c, doc, "");
  Scene scene;
  fs::path dir = fs::path(path).parent_path();
  FrameSettings& s = scene.settings;

  if (const json* o = optional(c, doc, "", "output")) {
    object(c, *o, "/output");
    s.width = uint32_t(uintegerOr(c, *o, "/output", "width", s.width));
    s.height = uint32_t(uintegerOr(c, *o, "/output", "height", s.height));
    s.msaa = uint32_t(uintegerOr(c, *o, "/output", "msaa", 1));
    if (s.msaa != 1 && s.msaa != 4) c.fail("/output/msaa", "must be 1 or 4");
    if (s.width == 0 || s.height == 0) c.fail("/output", "width and height must be at least 1");
  }
  if (const json* e = optional(c, doc, "", "effects")) {
    std::string list;
    if (e->is_string())
      list = e->get<std::string>();
    else {
      array(c, *e, "/effects");
      for (size_t i = 0; i < e->size(); ++i)
        list += (i ? "," : "") + string(c, (*e)[i], at("/effects", i));
    }
    try {
      s.effects = parseEffects(list);
    } catch (const std::invalid_argument& ex) {
      c.fail("/effects", ex.what());
    }
  }
  if (const json* p = optional(c, doc, "", "ssao")) {
    s.ssao.samples = uint32_t(uintegerOr(c, *p, "/ssao", "samples", s.ssao.samples));
    if (s.ssao.samples < 1 || s.ssao.samples > 64) c.fail("/ssao/samples", "must be in 1..64");
    s.ssao.radius = float(numberOr(c, *p, "/ssao", "radius", s.ssao.radius));
    s.ssao.bias = float(numberOr(c, *p, "/ssao", "bias", s.ssao.bias));
  }
  if (const json* p = optional(c, doc, "", "ssr")) {
    s.ssr.steps = uint32_t(uintegerOr(c, *p, "/ssr", "steps", s.ssr.steps));
    if (s.ssr.steps < 1 || s.ssr.steps > 1024) c.fail("/ssr/steps", "must be in 1..1024");
    s.ssr.thickness = float(numberOr(c, *p, "/ssr", "thickness", s.ssr.thickness));
    s.ssr.maxDistance = float(numberOr(c, *p, "/ssr", "maxDistance", s.ssr.maxDistance));
  }
  if (const json* p = optional(c, doc, "", "bloom")) {
    s.bloom.threshold = float(numberOr(c, *p, "/bloom", "threshold", s.bloom.threshold));
    s.bloom.intensity = float(numberOr(c, *p, "/bloom", "intensity", s.bloom.intensity));
    s.bloom.levels = uint32_t(uintegerOr(c, *p, "/bloom", "levels", s.bloom.levels));
    if (s.bloom.levels < 1 || s.bloom.levels > 12) c.fail("/bloom/levels", "must be in 1..12");
  }
  if (const json* p = optional(c, doc, "", "tonemap")) {
    s.exposure = float(numberOr(c, *p, "/tonemap", "exposure", 1.0));
    if (const json* op = optional(c, *p, "/tonemap", "operator")) {
      std::string o = string(c, *op, "/tonemap/operator");
      if (o == "aces")
        s.toneMap = shaders::ToneMapOperator::AcesFit;
      else if (o == "pbr-neutral")
        s.toneMap = shaders::ToneMapOperator::KhronosPbrNeutral;
      else if (o == "none")
        s.toneMap = shaders::ToneMapOperator::None;
      else
        c.fail("/tonemap/operator", "unknown operator '" + o + "' (aces, pbr-neutral, none)");
    }
  }
  if (const json* p = optional(c, doc, "", "grade")) {
    s.grade.contrast = float(numberOr(c, *p, "/grade", "contrast", 1.0));
    s.grade.saturation = float(numberOr(c, *p, "/grade", "saturation", 1.0));
    numbersOr(c, *p, "/grade", "lift", s.grade.lift, 3);
    numbersOr(c, *p, "/grade", "gamma", s.grade.gamma, 3);
    numbersOr(c, *p, "/grade", "gain", s.grade.gain, 3);
  }
  numbersOr(c, doc, "", "ambient", &scene.ambient.x, 3);

  if (const json* objs = optional(c, doc, "", "objects")) {
    array(c, *objs, "/objects");
    for (size_t i = 0; i < objs->size(); ++i) {
      std::string p = at("/objects", i);
      const json& o = object(c, (*objs)[i], p);
      glm::mat4 xf = readTransform(c, o, p);
      if (const json* g = optional(c, o, p, "gltf")) {
        std::string rel = string(c, *g, at(p, "gltf"));
        fs::path rp(rel);
        if (rp.is_absolute())
          c.fail(at(p, "gltf"),
                 "path '" + rel + "' is absolute; use a path relative to the scene file");
        for (auto& part : rp)
          if (part == "..")
            c.fail(at(p, "gltf"),
                   "path '" + rel + "' climbs out of the scene file's folder ('..')");
        Scene sub = loadGltf((dir / rp).string(), limits);
        if (sub.camera && !scene.camera) scene.camera = sub.camera;
        appendScene(scene, sub, xf);
        continue;
      }
      std::string prim = string(c, member(c, o, p, "primitive"), at(p, "primitive"));
      MeshData mesh;
      if (prim == "sphere")
        mesh = makeSphere(float(numberOr(c, o, p, "radius", 0.5)),
                          uint32_t(uintegerOr(c, o, p, "segments", 48)),
                          uint32_t(uintegerOr(c, o, p, "rings", 24)));
      else if (prim == "plane")
        mesh = makePlane(float(numberOr(c, o, p, "width", 10.0)),
                         float(numberOr(c, o, p, "depth", 10.0)));
      else if (prim == "cube")
        mesh = makeCube(float(numberOr(c, o, p, "size", 1.0)));
      else
        c.fail(at(p, "primitive"), "unknown primitive '" + prim + "' (sphere, plane, cube)");
      if (mesh.positions.size() > limits.maxVertices)
        c.fail(p, "the primitive has too many vertices");
      scene.meshes.push_back(std::move(mesh));
      MaterialData md;
      if (const json* m = optional(c, o, p, "material"))
        md = readMaterial(c, *m, at(p, "material"));
      else
        md = readMaterial(c, json::object(), at(p, "material"));
      scene.materials.push_back(md);
      scene.instances.push_back(
          {int(scene.meshes.size() - 1), int(scene.materials.size() - 1), xf});
    }
  }

  if (const json* ls = optional(c, doc, "", "lights")) {
    array(c, *ls, "/lights");
    for (size_t i = 0; i < ls->size(); ++i) {
      std::string p = at("/lights", i);
      const json& l = object(c, (*ls)[i], p);
      LightData ld;
      std::string type = string(c, member(c, l, p, "type"), at(p, "type"));
      if (type == "directional")
        ld.type = LightData::Type::Directional;
      else if (type == "point")
        ld.type = LightData::Type::Point;
      else if (type == "spot")
        ld.type = LightData::Type::Spot;
      else
        c.fail(at(p, "type"), "unknown light type '" + type + "'");
      numbersOr(c, l, p, "position", &ld.position.x, 3);
      numbersOr(c, l, p, "direction", &ld.direction.x, 3);
      numbersOr(c, l, p, "color", &ld.color.x, 3);
      ld.intensity = float(numberOr(c, l, p, "intensity", 1.0));
      ld.range = float(numberOr(c, l, p, "range", 0.0));
      ld.innerConeAngle = float(numberOr(c, l, p, "innerConeAngle", 0.0));
      ld.outerConeAngle = float(numberOr(c, l, p, "outerConeAngle", 0.7853981634));
      if (glm::length(ld.direction) == 0) c.fail(at(p, "direction"), "must not be zero");
      scene.lights.push_back(ld);
    }
  }

  if (const json* cam = optional(c, doc, "", "camera")) {
    std::string p = "/camera";
    object(c, *cam, p);
    float pos[3] = {0, 0, 5}, target[3] = {0, 0, 0}, up[3] = {0, 1, 0};
    numbersOr(c, *cam, p, "position", pos, 3);
    numbersOr(c, *cam, p, "target", target, 3);
    numbersOr(c, *cam, p, "up", up, 3);
    CameraData cd;
    glm::vec3 eye(pos[0], pos[1], pos[2]), at3(target[0], target[1], target[2]);
    if (glm::length(at3 - eye) == 0) c.fail(p, "position and target coincide");
    cd.view = glm::lookAtRH(eye, at3, glm::vec3(up[0], up[1], up[2]));
    cd.yfov = float(numberOr(c, *cam, p, "yfov", 0.8));
    cd.znear = float(numberOr(c, *cam, p, "znear", 0.1));
    cd.zfar = float(numberOr(c, *cam, p, "zfar", 0.0));
    if (!(cd.yfov > 0 && cd.yfov < 3.14159f)) c.fail(at(p, "yfov"), "must be in (0, pi)");
    if (!(cd.znear > 0)) c.fail(at(p, "znear"), "must be > 0");
    if (cd.zfar != 0 && !(cd.zfar > cd.znear))
      c.fail(at(p, "zfar"), "must be > znear (or 0 for an infinite far plane)");
    scene.camera = cd;
  }
  return scene;
}

Scene loadSceneOrBuiltin(const std::string& s, const LoadLimits& limits) {
  std::string ext = fs::path(s).extension().string();
  for (auto& ch : ext) ch = char(std::tolower(static_cast<unsigned char>(ch)));
  if (ext == ".gltf" || ext == ".glb") return loadGltf(s, limits);
  if (ext == ".json") return loadSceneFile(s, limits);
  for (auto& n : builtinSceneNames())
    if (n == s) return builtinScene(s);
  throw LoadError(
      s +
      ": not a .gltf, .glb or .json file, nor a built-in scene (demo, ssao, reflections, post)");
}

} // namespace tessera
