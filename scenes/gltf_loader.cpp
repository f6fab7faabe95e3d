// glTF 2.0 loader: .gltf (external or data-URI buffers/images) and .glb. Validates every index,
// range and count against the spec's rules before it reads or allocates.
#include "core/image_codecs.hpp"
#include "scenes/json_util.hpp"
#include "scenes/primitives.hpp"
#include "scenes/scene_loader.hpp"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <map>
#include <set>

namespace tessera {

using namespace jsonu;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

// Extensions Tessera implements; anything else in extensionsRequired is rejected.
const std::set<std::string> kSupportedExtensions = {"KHR_lights_punctual",
                                                    "KHR_materials_emissive_strength"};

std::string base64Decode(const Ctx& c, const std::string& ptr, std::string_view in) {
  auto val = [](char ch) -> int {
    if (ch >= 'A' && ch <= 'Z') return ch - 'A';
    if (ch >= 'a' && ch <= 'z') return ch - 'a' + 26;
    if (ch >= '0' && ch <= '9') return ch - '0' + 52;
    if (ch == '+') return 62;
    if (ch == '/') return 63;
    return -1;
  };
  std::string out;
  out.reserve(in.size() * 3 / 4);
  uint32_t acc = 0;
  int bits = 0;
  size_t i = 0;
  for (; i < in.size() && in[i] != '='; ++i) {
    int v = val(in[i]);
    if (v < 0) c.fail(ptr, "malformed data URI: invalid base64 character");
    acc = (acc << 6) | uint32_t(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(char((acc >> bits) & 0xFF));
    }
  }
  for (; i < in.size(); ++i)
    if (in[i] != '=') c.fail(ptr, "malformed data URI: data after base64 padding");
  return out;
}

struct Loader {
  Ctx c;
  fs::path dir;
  LoadLimits limits;
  json doc;
  std::string glbBin;
  bool hasGlbBin = false;
  std::vector<std::string> buffers;
  std::map<std::pair<int, bool>, int> imageTextures; // (image, srgb) -> scene texture
  std::vector<TextureData> decodedImages;
  std::vector<bool> decoded;
  Scene scene;

  // ---- URIs and buffers ----
  std::string readUri(const std::string& uri, const std::string& ptr) {
    if (uri.rfind("data:", 0) == 0) {
      auto comma = uri.find(',');
      if (comma == std::string::npos) c.fail(ptr, "malformed data URI: no ','");
      std::string meta = uri.substr(5, comma - 5);
      if (meta.size() < 7 || meta.substr(meta.size() - 7) != ";base64")
        c.fail(ptr, "malformed data URI: only base64 data URIs are supported");
      return base64Decode(c, ptr, std::string_view(uri).substr(comma + 1));
    }
    if (uri.find("://") != std::string::npos)
      c.fail(ptr, "URI '" + uri + "' is not a relative path (remote URIs are not fetched)");
    // Percent-decoding of the relative reference.
    std::string path;
    for (size_t i = 0; i < uri.size(); ++i) {
      if (uri[i] == '%' && i + 2 < uri.size() && std::isxdigit((unsigned char)uri[i + 1]) &&
          std::isxdigit((unsigned char)uri[i + 2])) {
        path.push_back(char(std::stoi(uri.substr(i + 1, 2), nullptr, 16)));
        i += 2;
      } else {
        path.push_back(uri[i]);
      }
    }
    fs::path rel(path);
    if (rel.is_absolute() || (!path.empty() && path[0] == '/'))
      c.fail(ptr,
             "URI '" + uri + "' is absolute; only paths relative to the glTF file are allowed");
    for (auto& part : rel)
      if (part == "..")
        c.fail(ptr, "URI '" + uri + "' climbs out of the glTF file's folder ('..')");
    return readFile(c, (dir / rel).string(), limits.maxFileBytes);
  }

  const std::string& buffer(size_t i, const std::string& ptr) {
    if (i >= buffers.size()) c.fail(ptr, "buffer index " + std::to_string(i) + " is out of range");
    return buffers[i];
  }

  void loadBuffers() {
    const json* bs = optional(c, doc, "", "buffers");
    if (!bs) return;
    array(c, *bs, "/buffers");
    for (size_t i = 0; i < bs->size(); ++i) {
      std::string p = at("/buffers", i);
      const json& b = object(c, (*bs)[i], p);
      uint64_t len = uinteger(c, member(c, b, p, "byteLength"), at(p, "byteLength"));
      std::string data;
      if (const json* uri = optional(c, b, p, "uri"))
        data = readUri(string(c, *uri, at(p, "uri")), at(p, "uri"));
      else if (i == 0 && hasGlbBin)
        data = glbBin;
      else
        c.fail(p, "buffer has no uri and is not the GLB binary chunk");
      if (data.size() < len)
        c.fail(p, "byteLength is " + std::to_string(len) + " but the data holds " +
                      std::to_string(data.size()) + " bytes");
      data.resize(len);
      buffers.push_back(std::move(data));
    }
  }

  // Returns the bytes of a buffer view after range checks.
  std::string_view bufferView(size_t index, const std::string& ptr, uint64_t* stride = nullptr) {
    const json& views = array(c, member(c, doc, "", "bufferViews"), "/bufferViews");
    if (index >= views.size())
      c.fail(ptr, "bufferView index " + std::to_string(index) + " is out of range");
    std::string p = at("/bufferViews", index);
    const json& v = object(c, views[index], p);
    const std::string& buf =
        buffer(uinteger(c, member(c, v, p, "buffer"), at(p, "buffer")), at(p, "buffer"));
    uint64_t off = uintegerOr(c, v, p, "byteOffset", 0);
    uint64_t len = uinteger(c, member(c, v, p, "byteLength"), at(p, "byteLength"));
    if (off > buf.size() || len > buf.size() - off)
      c.fail(p, "byte range [" + std::to_string(off) + ", " + std::to_string(off + len) +
                    ") is outside its buffer of " + std::to_string(buf.size()) + " bytes");
    if (stride) {
      *stride = uintegerOr(c, v, p, "byteStride", 0);
      if (*stride && (*stride < 4 || *stride > 252 || *stride % 4))
        c.fail(at(p, "byteStride"), "must be a multiple of 4 in [4, 252]");
    }
    return std::string_view(buf).substr(off, len);
  }

  // Reads accessor `index` as floats (components per element in `comps`).
  std::vector<float> accessorFloats(size_t index, const std::string& ptr, int wantComps,
                                    uint64_t maxCount) {
    const json& accs = array(c, member(c, doc, "", "accessors"), "/accessors");
    if (index >= accs.size())
      c.fail(ptr, "accessor index " + std::to_string(index) + " is out of range");
    std::string p = at("/accessors", index);
    const json& a = object(c, accs[index], p);
    if (optional(c, a, p, "sparse")) c.fail(at(p, "sparse"), "sparse accessors are not supported");
    uint64_t count = uinteger(c, member(c, a, p, "count"), at(p, "count"));
    if (count > maxCount)
      c.fail(at(p, "count"), "count " + std::to_string(count) + " is over the limit of " +
                                 std::to_string(maxCount));
    std::string type = string(c, member(c, a, p, "type"), at(p, "type"));
    int comps = type == "SCALAR" ? 1
                : type == "VEC2" ? 2
                : type == "VEC3" ? 3
                : type == "VEC4" ? 4
                                 : 0;
    if (comps == 0) c.fail(at(p, "type"), "type '" + type + "' is not SCALAR or VEC2..VEC4");
    if (comps != wantComps)
      c.fail(at(p, "type"), "expected " + std::to_string(wantComps) + " components, found " + type);
    uint64_t ct = uinteger(c, member(c, a, p, "componentType"), at(p, "componentType"));
    int csize = ct == 5126 || ct == 5125   ? 4
                : ct == 5123 || ct == 5122 ? 2
                : ct == 5121 || ct == 5120 ? 1
                                           : 0;
    if (!csize) c.fail(at(p, "componentType"), "unknown componentType " + std::to_string(ct));
    bool normalized = false;
    if (const json* n = optional(c, a, p, "normalized"))
      normalized = boolean(c, *n, at(p, "normalized"));
    std::vector<float> out(count * comps, 0.0f);
    const json* bv = optional(c, a, p, "bufferView");
    if (!bv) return out; // all zeros, per the spec
    uint64_t stride = 0;
    std::string_view bytes =
        bufferView(uinteger(c, *bv, at(p, "bufferView")), at(p, "bufferView"), &stride);
    uint64_t off = uintegerOr(c, a, p, "byteOffset", 0);
    uint64_t elem = uint64_t(csize) * comps;
    if (off % csize) c.fail(at(p, "byteOffset"), "is not a multiple of the component size");
    if (!stride) stride = elem;
    if (count) {
      // (count - 1) * stride + elem must fit: checked in 128-bit-safe steps.
      if (off > bytes.size() || (count - 1) > (bytes.size() - off) / stride ||
          (count - 1) * stride + elem > bytes.size() - off)
        c.fail(p, "count " + std::to_string(count) + " with stride " + std::to_string(stride) +
                      " reads past the end of its bufferView (" + std::to_string(bytes.size()) +
                      " bytes)");
    }
    for (uint64_t i = 0; i < count; ++i)
      for (int k = 0; k < comps; ++k) {
        const char* src = bytes.data() + off + i * stride + uint64_t(k) * csize;
        float v = 0;
        switch (ct) {
        case 5126:
          std::memcpy(&v, src, 4);
          break;
        case 5125: {
          uint32_t u;
          std::memcpy(&u, src, 4);
          v = float(u);
          break;
        }
        case 5123: {
          uint16_t u;
          std::memcpy(&u, src, 2);
          v = normalized ? u / 65535.0f : float(u);
          break;
        }
        case 5122: {
          int16_t s;
          std::memcpy(&s, src, 2);
          v = normalized ? std::max(s / 32767.0f, -1.0f) : float(s);
          break;
        }
        case 5121: {
          uint8_t u = uint8_t(*src);
          v = normalized ? u / 255.0f : float(u);
          break;
        }
        case 5120: {
          int8_t s = int8_t(*src);
          v = normalized ? std::max(s / 127.0f, -1.0f) : float(s);
          break;
        }
        }
        if (!std::isfinite(v)) c.fail(p, "element " + std::to_string(i) + " is not finite");
        out[i * comps + k] = v;
      }
    return out;
  }

  std::vector<uint32_t> accessorIndices(size_t index, const std::string& ptr) {
    const json& accs = array(c, member(c, doc, "", "accessors"), "/accessors");
    if (index >= accs.size())
      c.fail(ptr, "accessor index " + std::to_string(index) + " is out of range");
    std::string p = at("/accessors", index);
    uint64_t ct = uinteger(c, member(c, accs[index], p, "componentType"), at(p, "componentType"));
    if (ct != 5121 && ct != 5123 && ct != 5125)
      c.fail(at(p, "componentType"), "indices must be unsigned byte, short or int");
    std::vector<float> f = accessorFloats(index, ptr, 1, limits.maxIndices);
    // Floats hold integers exactly up to 2^24; larger uint32 indices are re-read exactly.
    std::vector<uint32_t> out(f.size());
    if (ct == 5125) {
      const json& a = accs[index];
      uint64_t stride = 0;
      std::string_view bytes =
          bufferView(uinteger(c, member(c, a, p, "bufferView"), at(p, "bufferView")), p, &stride);
      uint64_t off = uintegerOr(c, a, p, "byteOffset", 0);
      if (!stride) stride = 4;
      for (size_t i = 0; i < out.size(); ++i)
        std::memcpy(&out[i], bytes.data() + off + i * stride, 4);
    } else {
      for (size_t i = 0; i < out.size(); ++i) out[i] = uint32_t(f[i]);
    }
    return out;
  }

  // ---- images and textures ----
  TextureData decodeImage(size_t index) {
    const json& imgs = array(c, member(c, doc, "", "images"), "/images");
    std::string p = at("/images", index);
    const json& im = object(c, imgs[index], p);
    std::string bytes;
    if (const json* uri = optional(c, im, p, "uri"))
      bytes = readUri(string(c, *uri, at(p, "uri")), at(p, "uri"));
    else if (const json* bv = optional(c, im, p, "bufferView"))
      bytes = std::string(bufferView(uinteger(c, *bv, at(p, "bufferView")), at(p, "bufferView")));
    else
      c.fail(p, "image has neither uri nor bufferView");
    // glTF names the type by mimeType or the URI's extension, but files in the wild mislabel it:
    // the magic numbers decide.
    const auto* u8 = reinterpret_cast<const uint8_t*>(bytes.data());
    const bool png = bytes.size() >= 8 && std::memcmp(u8, "\x89PNG", 4) == 0;
    const bool jpeg = bytes.size() >= 3 && u8[0] == 0xFF && u8[1] == 0xD8;
    if (!png && !jpeg) c.fail(p, "image is neither PNG nor JPEG (the formats glTF core allows)");
    const std::span<const std::byte> file(reinterpret_cast<const std::byte*>(bytes.data()),
                                          bytes.size());
    const DecodeLimits dl{limits.maxImageDimension, limits.maxImagePixels};
    RgbaPixels<uint8_t> px;
    try {
      px = png ? decodePng8(file, dl) : decodeJpeg8(file, dl);
    } catch (const std::runtime_error& e) {
      c.fail(p, std::string("image failed to decode: ") + e.what());
    }
    TextureData t;
    t.name = "image " + std::to_string(index);
    t.width = px.width, t.height = px.height;
    t.rgba8 = std::move(px.rgba);
    return t;
  }

  const TextureData& image(size_t index) {
    if (!decoded[index]) decodedImages[index] = decodeImage(index), decoded[index] = true;
    return decodedImages[index];
  }

  // Scene texture for glTF texture `texIndex` in the given colour space.
  int texture(size_t texIndex, bool srgb, const std::string& ptr, SamplerDescriptor* sampler) {
    const json& texs = array(c, member(c, doc, "", "textures"), "/textures");
    if (texIndex >= texs.size())
      c.fail(ptr, "texture index " + std::to_string(texIndex) + " is out of range");
    std::string p = at("/textures", texIndex);
    const json& t = object(c, texs[texIndex], p);
    const json* src = optional(c, t, p, "source");
    if (!src) c.fail(p, "texture has no source image (no supported image extension)");
    size_t img = uinteger(c, *src, at(p, "source"));
    if (img >= decoded.size())
      c.fail(at(p, "source"), "image index " + std::to_string(img) + " is out of range");
    if (sampler) {
      if (const json* si = optional(c, t, p, "sampler"))
        *sampler = samplerDesc(uinteger(c, *si, at(p, "sampler")), at(p, "sampler"));
    }
    auto key = std::make_pair(int(img), srgb);
    auto it = imageTextures.find(key);
    if (it != imageTextures.end()) return it->second;
    TextureData td = image(img);
    td.srgb = srgb;
    scene.textures.push_back(std::move(td));
    return imageTextures[key] = int(scene.textures.size() - 1);
  }

  SamplerDescriptor samplerDesc(size_t index, const std::string& ptr) {
    const json& ss = array(c, member(c, doc, "", "samplers"), "/samplers");
    if (index >= ss.size())
      c.fail(ptr, "sampler index " + std::to_string(index) + " is out of range");
    std::string p = at("/samplers", index);
    const json& s = object(c, ss[index], p);
    SamplerDescriptor d = defaultSampler();
    auto wrap = [&](const char* key) {
      uint64_t w = uintegerOr(c, s, p, key, 10497);
      if (w == 33071) return AddressMode::ClampToEdge;
      if (w == 33648) return AddressMode::MirrorRepeat;
      if (w == 10497) return AddressMode::Repeat;
      c.fail(at(p, key), "unknown wrap mode " + std::to_string(w));
    };
    d.addressModeU = wrap("wrapS");
    d.addressModeV = wrap("wrapT");
    if (const json* mag = optional(c, s, p, "magFilter"))
      d.magFilter =
          uinteger(c, *mag, at(p, "magFilter")) == 9728 ? FilterMode::Nearest : FilterMode::Linear;
    if (const json* mn = optional(c, s, p, "minFilter")) {
      uint64_t m = uinteger(c, *mn, at(p, "minFilter"));
      d.minFilter =
          (m == 9728 || m == 9984 || m == 9986) ? FilterMode::Nearest : FilterMode::Linear;
      d.mipmapFilter =
          (m == 9986 || m == 9987) ? MipmapFilterMode::Linear : MipmapFilterMode::Nearest;
      if (m == 9728 || m == 9729) d.lodMaxClamp = 0.0f; // no mipmapping
    }
    return d;
  }

  static SamplerDescriptor defaultSampler() {
    // glTF leaves unspecified filtering to the implementation: trilinear, repeat.
    SamplerDescriptor d;
    d.addressModeU = d.addressModeV = AddressMode::Repeat;
    d.magFilter = d.minFilter = FilterMode::Linear;
    d.mipmapFilter = MipmapFilterMode::Linear;
    return d;
  }

  // ---- materials ----
  std::vector<int> materialMap;
  int defaultMaterial = -1;

  void loadMaterials() {
    const json* ms = optional(c, doc, "", "materials");
    if (!ms) return;
    array(c, *ms, "/materials");
    for (size_t i = 0; i < ms->size(); ++i) {
      std::string p = at("/materials", i);
      const json& m = object(c, (*ms)[i], p);
      MaterialData md;
      md.name = m.contains("name") && m["name"].is_string() ? m["name"].get<std::string>()
                                                            : "material " + std::to_string(i);
      md.sampler = defaultSampler();
      int mrTex = -1, occTex = -1;
      if (const json* pbr = optional(c, m, p, "pbrMetallicRoughness")) {
        std::string pp = at(p, "pbrMetallicRoughness");
        object(c, *pbr, pp);
        numbersOr(c, *pbr, pp, "baseColorFactor", &md.baseColorFactor.x, 4);
        md.metallic = float(numberOr(c, *pbr, pp, "metallicFactor", 1.0));
        md.roughness = float(numberOr(c, *pbr, pp, "roughnessFactor", 1.0));
        if (const json* t = optional(c, *pbr, pp, "baseColorTexture"))
          md.baseColorTexture =
              texture(uinteger(c, member(c, *t, at(pp, "baseColorTexture"), "index"),
                               at(at(pp, "baseColorTexture"), "index")),
                      true, at(pp, "baseColorTexture"), &md.sampler);
        if (const json* t = optional(c, *pbr, pp, "metallicRoughnessTexture"))
          mrTex = int(uinteger(c, member(c, *t, at(pp, "metallicRoughnessTexture"), "index"),
                               at(at(pp, "metallicRoughnessTexture"), "index")));
      }
      if (const json* t = optional(c, m, p, "normalTexture")) {
        std::string tp = at(p, "normalTexture");
        md.normalTexture =
            texture(uinteger(c, member(c, *t, tp, "index"), at(tp, "index")), false, tp, nullptr);
        md.normalScale = float(numberOr(c, *t, tp, "scale", 1.0));
      }
      if (const json* t = optional(c, m, p, "occlusionTexture")) {
        std::string tp = at(p, "occlusionTexture");
        occTex = int(uinteger(c, member(c, *t, tp, "index"), at(tp, "index")));
        md.occlusionStrength = float(numberOr(c, *t, tp, "strength", 1.0));
      }
      numbersOr(c, m, p, "emissiveFactor", &md.emissive.x, 3);
      if (const json* ext = optional(c, m, p, "extensions"))
        if (const json* es =
                optional(c, *ext, at(p, "extensions"), "KHR_materials_emissive_strength"))
          md.emissive *=
              float(numberOr(c, *es, at(at(p, "extensions"), "KHR_materials_emissive_strength"),
                             "emissiveStrength", 1.0));
      // Pack occlusion into R of the metallic-roughness texture (the shader reads O, R, M from
      // one texture), combining two images when they differ.
      if (mrTex >= 0 || occTex >= 0) {
        int mr = mrTex >= 0 ? texture(size_t(mrTex), false, p, nullptr) : -1;
        int oc = occTex >= 0 ? texture(size_t(occTex), false, p, nullptr) : -1;
        if (oc < 0 || oc == mr) {
          md.metallicRoughnessTexture = mr;
          md.occlusionTexture = oc;
        } else {
          TextureData combined = mr >= 0 ? scene.textures[mr] : scene.textures[oc];
          combined.name = md.name + " ORM";
          const TextureData& occ = scene.textures[oc];
          for (uint32_t y = 0; y < combined.height; ++y)
            for (uint32_t x = 0; x < combined.width; ++x) {
              uint32_t ox = x * occ.width / combined.width, oy = y * occ.height / combined.height;
              combined.rgba8[(size_t(y) * combined.width + x) * 4] =
                  occ.rgba8[(size_t(oy) * occ.width + ox) * 4];
              if (mr < 0)
                combined.rgba8[(size_t(y) * combined.width + x) * 4 + 1] =
                    combined.rgba8[(size_t(y) * combined.width + x) * 4 + 2] = 255;
            }
          scene.textures.push_back(std::move(combined));
          md.metallicRoughnessTexture = md.occlusionTexture = int(scene.textures.size() - 1);
        }
      }
      scene.materials.push_back(md);
      materialMap.push_back(int(scene.materials.size() - 1));
    }
  }

  int materialFor(const json& prim, const std::string& p) {
    if (const json* m = optional(c, prim, p, "material")) {
      uint64_t i = uinteger(c, *m, at(p, "material"));
      if (i >= materialMap.size())
        c.fail(at(p, "material"), "material index " + std::to_string(i) + " is out of range");
      return materialMap[i];
    }
    if (defaultMaterial < 0) {
      MaterialData d; // glTF default material: white, metallic 1, roughness 1
      d.name = "default material";
      d.sampler = defaultSampler();
      scene.materials.push_back(d);
      defaultMaterial = int(scene.materials.size() - 1);
    }
    return defaultMaterial;
  }

  // ---- meshes ----
  std::vector<std::vector<std::pair<int, int>>> meshPrims; // per glTF mesh: (scene mesh, material)

  void loadMeshes() {
    const json* ms = optional(c, doc, "", "meshes");
    if (!ms) return;
    array(c, *ms, "/meshes");
    for (size_t i = 0; i < ms->size(); ++i) {
      std::string p = at("/meshes", i);
      const json& prims = array(c, member(c, (*ms)[i], p, "primitives"), at(p, "primitives"));
      std::vector<std::pair<int, int>> out;
      for (size_t k = 0; k < prims.size(); ++k) {
        std::string pp = at(at(p, "primitives"), k);
        const json& prim = object(c, prims[k], pp);
        uint64_t mode = uintegerOr(c, prim, pp, "mode", 4);
        if (mode < 4 || mode > 6) continue; // points and lines are not part of the PBR path
        const json& attrs = object(c, member(c, prim, pp, "attributes"), at(pp, "attributes"));
        std::string ap = at(pp, "attributes");
        MeshData md;
        md.name = ((*ms)[i].contains("name") && (*ms)[i]["name"].is_string()
                       ? (*ms)[i]["name"].get<std::string>()
                       : "mesh " + std::to_string(i)) +
                  (prims.size() > 1 ? "." + std::to_string(k) : "");
        auto pos = accessorFloats(uinteger(c, member(c, attrs, ap, "POSITION"), at(ap, "POSITION")),
                                  at(ap, "POSITION"), 3, limits.maxVertices);
        size_t nv = pos.size() / 3;
        for (size_t v = 0; v < nv; ++v)
          md.positions.push_back({pos[3 * v], pos[3 * v + 1], pos[3 * v + 2]});
        auto sameCount = [&](const std::vector<float>& f, int comps, const char* name) {
          if (f.size() / comps != nv)
            c.fail(at(ap, name), std::string(name) + " has a different count than POSITION");
        };
        if (const json* a = optional(c, attrs, ap, "NORMAL")) {
          auto n = accessorFloats(uinteger(c, *a, at(ap, "NORMAL")), at(ap, "NORMAL"), 3,
                                  limits.maxVertices);
          sameCount(n, 3, "NORMAL");
          for (size_t v = 0; v < nv; ++v)
            md.normals.push_back({n[3 * v], n[3 * v + 1], n[3 * v + 2]});
        }
        if (const json* a = optional(c, attrs, ap, "TEXCOORD_0")) {
          auto t = accessorFloats(uinteger(c, *a, at(ap, "TEXCOORD_0")), at(ap, "TEXCOORD_0"), 2,
                                  limits.maxVertices);
          sameCount(t, 2, "TEXCOORD_0");
          for (size_t v = 0; v < nv; ++v) md.uvs.push_back({t[2 * v], t[2 * v + 1]});
        }
        if (const json* a = optional(c, attrs, ap, "TANGENT")) {
          auto t = accessorFloats(uinteger(c, *a, at(ap, "TANGENT")), at(ap, "TANGENT"), 4,
                                  limits.maxVertices);
          sameCount(t, 4, "TANGENT");
          for (size_t v = 0; v < nv; ++v)
            md.tangents.push_back(
                {t[4 * v], t[4 * v + 1], t[4 * v + 2], t[4 * v + 3] < 0 ? -1.0f : 1.0f});
        }
        std::vector<uint32_t> idx;
        if (const json* a = optional(c, prim, pp, "indices")) {
          idx = accessorIndices(uinteger(c, *a, at(pp, "indices")), at(pp, "indices"));
          for (size_t j = 0; j < idx.size(); ++j)
            if (idx[j] >= nv)
              c.fail(at(pp, "indices"), "index " + std::to_string(idx[j]) + " at position " +
                                            std::to_string(j) + " is >= the vertex count " +
                                            std::to_string(nv));
        } else {
          idx.resize(nv);
          for (size_t v = 0; v < nv; ++v) idx[v] = uint32_t(v);
        }
        // Strips and fans become lists (glTF modes 5 and 6).
        if (mode == 5) {
          for (size_t j = 0; j + 2 < idx.size(); ++j)
            if (j % 2 == 0)
              md.indices.insert(md.indices.end(), {idx[j], idx[j + 1], idx[j + 2]});
            else
              md.indices.insert(md.indices.end(), {idx[j + 1], idx[j], idx[j + 2]});
        } else if (mode == 6) {
          for (size_t j = 1; j + 1 < idx.size(); ++j)
            md.indices.insert(md.indices.end(), {idx[0], idx[j], idx[j + 1]});
        } else {
          if (idx.size() % 3)
            c.fail(pp, "triangle list has " + std::to_string(idx.size()) +
                           " indices, not a multiple of 3");
          md.indices = std::move(idx);
        }
        if (md.normals.empty()) generateNormals(md);
        if (md.tangents.empty()) generateTangents(md);
        int mat = materialFor(prim, pp);
        scene.meshes.push_back(std::move(md));
        out.push_back({int(scene.meshes.size() - 1), mat});
      }
      meshPrims.push_back(std::move(out));
    }
  }

  // ---- nodes, cameras, lights ----
  glm::mat4 nodeLocal(const json& n, const std::string& p) {
    if (const json* m = optional(c, n, p, "matrix")) {
      float v[16];
      numbers(c, *m, at(p, "matrix"), v, 16);
      return glm::make_mat4(v);
    }
    float t[3] = {0, 0, 0}, r[4] = {0, 0, 0, 1}, s[3] = {1, 1, 1};
    numbersOr(c, n, p, "translation", t, 3);
    numbersOr(c, n, p, "rotation", r, 4);
    numbersOr(c, n, p, "scale", s, 3);
    glm::quat q(r[3], r[0], r[1], r[2]);
    float ql = glm::length(q);
    q = ql > 0 ? q / ql : glm::quat(1, 0, 0, 0);
    return glm::translate(glm::mat4(1.0f), glm::vec3(t[0], t[1], t[2])) * glm::mat4_cast(q) *
           glm::scale(glm::mat4(1.0f), glm::vec3(s[0], s[1], s[2]));
  }

  void visit(size_t index, const glm::mat4& parent, std::vector<int>& stack) {
    const json& nodes = array(c, member(c, doc, "", "nodes"), "/nodes");
    std::string p = at("/nodes", index);
    if (index >= nodes.size()) c.fail(p, "node index is out of range");
    for (int s : stack)
      if (size_t(s) == index) c.fail(p, "node hierarchy has a cycle");
    const json& n = object(c, nodes[index], p);
    glm::mat4 world = parent * nodeLocal(n, p);
    if (const json* m = optional(c, n, p, "mesh")) {
      uint64_t mi = uinteger(c, *m, at(p, "mesh"));
      if (mi >= meshPrims.size())
        c.fail(at(p, "mesh"), "mesh index " + std::to_string(mi) + " is out of range");
      for (auto [mesh, mat] : meshPrims[mi]) scene.instances.push_back({mesh, mat, world});
    }
    if (const json* cam = optional(c, n, p, "camera"); cam && !scene.camera) {
      const json& cams = array(c, member(c, doc, "", "cameras"), "/cameras");
      uint64_t ci = uinteger(c, *cam, at(p, "camera"));
      if (ci >= cams.size()) c.fail(at(p, "camera"), "camera index is out of range");
      std::string cp = at("/cameras", ci);
      std::string type = string(c, member(c, cams[ci], cp, "type"), at(cp, "type"));
      if (type == "perspective") {
        const json& pp = object(c, member(c, cams[ci], cp, "perspective"), at(cp, "perspective"));
        std::string ppp = at(cp, "perspective");
        CameraData cd;
        cd.yfov = float(number(c, member(c, pp, ppp, "yfov"), at(ppp, "yfov")));
        cd.znear = float(number(c, member(c, pp, ppp, "znear"), at(ppp, "znear")));
        cd.zfar = float(numberOr(c, pp, ppp, "zfar", 0.0)); // absent: infinite far plane
        if (const json* ar = optional(c, pp, ppp, "aspectRatio"))
          cd.aspect = float(number(c, *ar, at(ppp, "aspectRatio")));
        if (!(cd.yfov > 0 && cd.yfov < 3.14159f)) c.fail(at(ppp, "yfov"), "must be in (0, pi)");
        if (!(cd.znear > 0)) c.fail(at(ppp, "znear"), "must be > 0");
        if (cd.zfar != 0 && !(cd.zfar > cd.znear)) c.fail(at(ppp, "zfar"), "must be > znear");
        cd.view = glm::inverse(world);
        scene.camera = cd;
      }
    }
    if (const json* ext = optional(c, n, p, "extensions"))
      if (const json* kl = optional(c, *ext, at(p, "extensions"), "KHR_lights_punctual")) {
        std::string lp = at(at(p, "extensions"), "KHR_lights_punctual");
        uint64_t li = uinteger(c, member(c, *kl, lp, "light"), at(lp, "light"));
        if (li >= lights.size()) c.fail(at(lp, "light"), "light index is out of range");
        LightData l = lights[li];
        l.position = glm::vec3(world[3]);
        l.direction = glm::normalize(glm::vec3(world * glm::vec4(0, 0, -1, 0)));
        scene.lights.push_back(l);
      }
    if (const json* ch = optional(c, n, p, "children")) {
      array(c, *ch, at(p, "children"));
      stack.push_back(int(index));
      for (size_t k = 0; k < ch->size(); ++k)
        visit(uinteger(c, (*ch)[k], at(at(p, "children"), k)), world, stack);
      stack.pop_back();
    }
  }

  std::vector<LightData> lights;
  void loadLights() {
    const json* ext = optional(c, doc, "", "extensions");
    if (!ext) return;
    const json* kl = optional(c, *ext, "/extensions", "KHR_lights_punctual");
    if (!kl) return;
    std::string p = "/extensions/KHR_lights_punctual";
    const json& ls = array(c, member(c, *kl, p, "lights"), at(p, "lights"));
    for (size_t i = 0; i < ls.size(); ++i) {
      std::string lp = at(at(p, "lights"), i);
      LightData l;
      std::string type = string(c, member(c, ls[i], lp, "type"), at(lp, "type"));
      if (type == "directional")
        l.type = LightData::Type::Directional;
      else if (type == "point")
        l.type = LightData::Type::Point;
      else if (type == "spot")
        l.type = LightData::Type::Spot;
      else
        c.fail(at(lp, "type"), "unknown light type '" + type + "'");
      numbersOr(c, ls[i], lp, "color", &l.color.x, 3);
      l.intensity = float(numberOr(c, ls[i], lp, "intensity", 1.0));
      l.range = float(numberOr(c, ls[i], lp, "range", 0.0));
      if (const json* sp = optional(c, ls[i], lp, "spot")) {
        l.innerConeAngle = float(numberOr(c, *sp, at(lp, "spot"), "innerConeAngle", 0.0));
        l.outerConeAngle = float(numberOr(c, *sp, at(lp, "spot"), "outerConeAngle", 0.7853981634));
      }
      lights.push_back(l);
    }
  }

  void parseGlb(const std::string& bytes) {
    auto u32 = [&](size_t off) {
      uint32_t v;
      std::memcpy(&v, bytes.data() + off, 4);
      return v;
    };
    if (bytes.size() < 20) throw LoadError(c.file + ": truncated GLB (shorter than its header)");
    if (u32(4) != 2)
      throw LoadError(c.file + ": GLB version " + std::to_string(u32(4)) + " is not 2");
    if (u32(8) > bytes.size())
      throw LoadError(c.file + ": truncated GLB (header length " + std::to_string(u32(8)) +
                      ", file " + std::to_string(bytes.size()) + ")");
    size_t off = 12;
    bool haveJson = false;
    while (off + 8 <= u32(8)) {
      uint32_t len = u32(off), type = u32(off + 4);
      if (uint64_t(off) + 8 + len > u32(8))
        throw LoadError(c.file + ": truncated GLB chunk at byte " + std::to_string(off));
      std::string chunk = bytes.substr(off + 8, len);
      if (type == 0x4E4F534A && !haveJson)
        doc = parse(c, chunk), haveJson = true;
      else if (type == 0x004E4942 && !hasGlbBin)
        glbBin = std::move(chunk), hasGlbBin = true;
      off += 8 + ((len + 3) & ~3u);
    }
    if (!haveJson) throw LoadError(c.file + ": GLB has no JSON chunk");
  }

  Scene load(const std::string& path) { return loadBytes(readFile(c, path, limits.maxFileBytes)); }

  Scene loadBytes(const std::string& bytes) {
    if (bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0)
      parseGlb(bytes);
    else
      doc = parse(c, bytes);
    object(c, doc, "");
    const json& asset = object(c, member(c, doc, "", "asset"), "/asset");
    std::string version = string(c, member(c, asset, "/asset", "version"), "/asset/version");
    if (version.rfind("2.", 0) != 0)
      c.fail("/asset/version", "glTF version '" + version + "' is not 2.x");
    if (const json* req = optional(c, doc, "", "extensionsRequired")) {
      array(c, *req, "/extensionsRequired");
      for (size_t i = 0; i < req->size(); ++i) {
        std::string e = string(c, (*req)[i], at("/extensionsRequired", i));
        if (!kSupportedExtensions.count(e))
          c.fail(at("/extensionsRequired", i), "required extension '" + e + "' is not supported");
      }
    }
    if (const json* imgs = optional(c, doc, "", "images")) {
      array(c, *imgs, "/images");
      decodedImages.resize(imgs->size());
      decoded.assign(imgs->size(), false);
    }
    loadBuffers();
    loadLights();
    loadMaterials();
    loadMeshes();
    std::vector<size_t> roots;
    if (const json* scenes = optional(c, doc, "", "scenes")) {
      array(c, *scenes, "/scenes");
      size_t si = uintegerOr(c, doc, "", "scene", 0);
      if (si >= scenes->size()) c.fail("/scene", "scene index is out of range");
      std::string sp = at("/scenes", si);
      if (const json* ns = optional(c, (*scenes)[si], sp, "nodes")) {
        array(c, *ns, at(sp, "nodes"));
        for (size_t k = 0; k < ns->size(); ++k)
          roots.push_back(uinteger(c, (*ns)[k], at(at(sp, "nodes"), k)));
      }
    } else if (const json* nodes = optional(c, doc, "", "nodes")) {
      // No scenes: every node that is nobody's child is a root.
      array(c, *nodes, "/nodes");
      std::set<size_t> children;
      for (auto& n : *nodes)
        if (n.is_object() && n.contains("children") && n["children"].is_array())
          for (auto& ch : n["children"])
            if (ch.is_number_unsigned()) children.insert(ch.get<size_t>());
      for (size_t i = 0; i < nodes->size(); ++i)
        if (!children.count(i)) roots.push_back(i);
    }
    std::vector<int> stack;
    for (size_t r : roots) visit(r, glm::mat4(1.0f), stack);
    // A plain glTF: its own lights, no ambient, no effects (documented defaults).
    scene.ambient = glm::vec3(0.0f);
    scene.settings.effects = Effects{};
    return std::move(scene);
  }
};

} // namespace

Scene loadGltfBytes(const std::string& bytes, const std::string& name, const std::string& dir,
                    const LoadLimits& limits) {
  Loader l;
  l.c.file = name;
  l.dir = dir;
  l.limits = limits;
  try {
    return l.loadBytes(bytes);
  } catch (const nlohmann::json::exception& e) {
    throw LoadError(name + ": " + e.what()); // any JSON access the checks above missed
  }
}

Scene loadGltf(const std::string& path, const LoadLimits& limits) {
  Loader l;
  l.c.file = path;
  l.dir = fs::path(path).parent_path();
  l.limits = limits;
  try {
    return l.load(path);
  } catch (const nlohmann::json::exception& e) {
    throw LoadError(path + ": " + e.what());
  }
}

} // namespace tessera
