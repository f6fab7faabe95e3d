#include "scenes/gltf_writer.hpp"

#include <OpenImageIO/imageio.h>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace tessera::test {

namespace fs = std::filesystem;

std::string tempDir(const std::string& name) {
  fs::path p =
      fs::temp_directory_path() / ("tessera-test-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

std::string base64(const std::string& in) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    uint32_t v = uint8_t(in[i]) << 16 | uint8_t(in[i + 1]) << 8 | uint8_t(in[i + 2]);
    out += t[v >> 18], out += t[(v >> 12) & 63], out += t[(v >> 6) & 63], out += t[v & 63];
  }
  if (i + 1 == in.size()) {
    uint32_t v = uint8_t(in[i]) << 16;
    out += t[v >> 18], out += t[(v >> 12) & 63], out += "==";
  } else if (i + 2 == in.size()) {
    uint32_t v = uint8_t(in[i]) << 16 | uint8_t(in[i + 1]) << 8;
    out += t[v >> 18], out += t[(v >> 12) & 63], out += t[(v >> 6) & 63], out += "=";
  }
  return out;
}

namespace {
template <class T>
void append(std::string& bin, const std::vector<T>& v) {
  bin.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  while (bin.size() % 4) bin.push_back(0);
}
// The texture, written by OpenImageIO (an encoder independent of the loader's decoders).
std::string imageBytes(bool jpeg) {
  // PNG: 2x2 RGBA, red, green / blue, white. JPEG: 8x8 RGB of kJpegColour, one block, so that
  // only its DC terms carry it.
  const uint8_t png[16] = {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255};
  uint8_t rgb[8 * 8 * 3];
  for (int i = 0; i < 64 * 3; ++i) rgb[i] = GltfQuad::kJpegColour[i % 3];
  std::string path = (fs::temp_directory_path() /
                      ("tessera-image-" + std::to_string(::getpid()) + (jpeg ? ".jpg" : ".png")))
                         .string();
  auto out = OIIO::ImageOutput::create(path);
  OIIO::ImageSpec spec(jpeg ? 8 : 2, jpeg ? 8 : 2, jpeg ? 3 : 4, OIIO::TypeDesc::UINT8);
  if (jpeg) spec.attribute("Compression", "jpeg:100");
  out->open(path, spec);
  out->write_image(OIIO::TypeDesc::UINT8, jpeg ? static_cast<const void*>(rgb) : png);
  out->close();
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  fs::remove(path);
  return bytes;
}
} // namespace

GltfFile makeQuad(const GltfQuad& q, const std::string& dir) {
  using nlohmann::json;
  GltfFile f;
  std::vector<float> pos = {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0};
  std::vector<float> nrm = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
  std::vector<float> uv = {0, 1, 1, 1, 1, 0, 0, 0};
  std::vector<float> tan = {1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1};
  std::vector<uint16_t> idx = {0, 1, 2, 0, 2, 3};
  json views = json::array(), accessors = json::array();
  auto add = [&](const auto& data, const char* type, int comp, int count, bool index) {
    size_t off = f.bin.size();
    append(f.bin, data);
    views.push_back(
        {{"buffer", 0}, {"byteOffset", off}, {"byteLength", data.size() * sizeof(data[0])}});
    json a = {{"bufferView", views.size() - 1},
              {"componentType", comp},
              {"count", count},
              {"type", type}};
    if (!index && std::string(type) == "VEC3") a["min"] = {-1, -1, 0}, a["max"] = {1, 1, 0};
    accessors.push_back(a);
    return int(accessors.size() - 1);
  };
  json attrs = {{"POSITION", add(pos, "VEC3", 5126, 4, false)},
                {"NORMAL", add(nrm, "VEC3", 5126, 4, false)},
                {"TEXCOORD_0", add(uv, "VEC2", 5126, 4, false)}};
  if (q.tangents) attrs["TANGENT"] = add(tan, "VEC4", 5126, 4, false);
  int indices = add(idx, "SCALAR", 5123, 6, true);
  f.doc = {
      {"asset", {{"version", "2.0"}}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0, 1}}}}},
      {"nodes",
       {{{"mesh", 0}, {"translation", {0, 0, -3}}, {"children", {2}}},
        {{"camera", 0}, {"translation", {0, 0, 1}}},
        {{"mesh", 0}, {"translation", {0.5, 0, 0}}, {"scale", {0.25, 0.25, 0.25}}}}},
      {"cameras", {{{"type", "perspective"}, {"perspective", {{"yfov", 0.9}, {"znear", 0.1}}}}}},
      {"meshes",
       {{{"primitives", {{{"attributes", attrs}, {"indices", indices}, {"material", 0}}}}}}},
      {"materials",
       {{{"pbrMetallicRoughness",
          {{"baseColorFactor", {1, 1, 1, 1}},
           {"metallicFactor", 0.0},
           {"roughnessFactor", 0.5}}}}}}};
  if (q.texture) {
    std::string png = imageBytes(q.jpeg);
    if (q.textureInBuffer) {
      size_t off = f.bin.size();
      f.bin += png;
      while (f.bin.size() % 4) f.bin.push_back(0);
      views.push_back({{"buffer", 0}, {"byteOffset", off}, {"byteLength", png.size()}});
      f.doc["images"] = {
          {{"bufferView", views.size() - 1}, {"mimeType", q.jpeg ? "image/jpeg" : "image/png"}}};
    } else {
      const char* name = q.jpeg ? "albedo.jpg" : "albedo.png";
      std::ofstream(fs::path(dir) / name, std::ios::binary) << png;
      f.doc["images"] = {{{"uri", name}}};
    }
    f.doc["samplers"] = {
        {{"magFilter", 9728}, {"minFilter", 9728}, {"wrapS", 33071}, {"wrapT", 33071}}};
    f.doc["textures"] = {{{"source", 0}, {"sampler", 0}}};
    f.doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
  }
  f.doc["bufferViews"] = views;
  f.doc["accessors"] = accessors;
  f.doc["buffers"] = {{{"byteLength", f.bin.size()}}};
  return f;
}

void writeGltf(const std::string& path, GltfFile f, GltfQuad::Buffer mode) {
  // A uri set by the caller (error-case edits) is kept.
  bool keep = f.doc["buffers"][0].contains("uri");
  if (mode == GltfQuad::Buffer::DataUri && !keep)
    f.doc["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64(f.bin);
  if (mode == GltfQuad::Buffer::External && !keep) {
    f.doc["buffers"][0]["uri"] = "quad.bin";
    std::ofstream(fs::path(path).parent_path() / "quad.bin", std::ios::binary) << f.bin;
  }
  if (mode != GltfQuad::Buffer::Glb) {
    std::ofstream(path) << f.doc.dump(1);
    return;
  }
  std::string json = f.doc.dump();
  while (json.size() % 4) json.push_back(' ');
  std::string bin = f.bin;
  while (bin.size() % 4) bin.push_back(0);
  auto u32 = [](std::string& s, uint32_t v) { s.append(reinterpret_cast<const char*>(&v), 4); };
  std::string out = "glTF";
  u32(out, 2);
  u32(out, uint32_t(12 + 8 + json.size() + 8 + bin.size()));
  u32(out, uint32_t(json.size()));
  u32(out, 0x4E4F534A);
  out += json;
  u32(out, uint32_t(bin.size()));
  u32(out, 0x004E4942);
  out += bin;
  std::ofstream(path, std::ios::binary) << out;
}

} // namespace tessera::test
