#include "core/trace_reader.hpp"

#include <nlohmann/json.hpp>
#include <set>

namespace tessera {

using nlohmann::json;

namespace {

struct Reader {
  uint64_t blobBytes;
  std::set<int64_t> ids;
  TraceSummary sum;

  [[noreturn]] void fail(const std::string& at, const std::string& what) const {
    throw TraceError("trace: " + at + ": " + what);
  }
  const json& field(const json& o, const std::string& at, const char* k) const {
    if (!o.is_object()) fail(at, "expected an object");
    auto it = o.find(k);
    if (it == o.end()) fail(at, std::string("missing '") + k + "'");
    return *it;
  }
  uint64_t uint(const json& o, const std::string& at, const char* k) const {
    const json& v = field(o, at, k);
    if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<int64_t>() >= 0))
      fail(at + "/" + k, "expected an unsigned integer");
    return v.get<uint64_t>();
  }
  void ref(const json& o, const std::string& at, const char* k) const {
    int64_t id = int64_t(uint(o, at, k));
    if (!ids.count(id))
      fail(at + "/" + k,
           "refers to object " + std::to_string(id) + ", which no earlier command created");
  }
  void oneOf(const json& o, const std::string& at, const char* k,
             std::initializer_list<const char*> allowed) const {
    const json& v = field(o, at, k);
    if (!v.is_string()) fail(at + "/" + k, "expected a string");
    for (const char* a : allowed)
      if (v.get<std::string>() == a) return;
    fail(at + "/" + k, "'" + v.get<std::string>() + "' is not a valid value");
  }
  void blob(const json& o, const std::string& at, const char* k) const {
    const json& b = field(o, at, k);
    uint64_t off = uint(b, at + "/" + k, "offset"), size = uint(b, at + "/" + k, "size");
    if (off > blobBytes || size > blobBytes - off)
      fail(at + "/" + k, "blob range is outside the blob file");
  }
  void create(const json& c, const std::string& at) {
    int64_t id = int64_t(uint(c, at, "id"));
    if (!ids.insert(id).second)
      fail(at + "/id", "object " + std::to_string(id) + " is created twice");
    ++sum.objects;
  }
  void view(const json& v, const std::string& at) const {
    ref(v, at, "texture");
    oneOf(v, at, "dimension", {"1d", "2d", "2d-array", "cube", "cube-array", "3d"});
    oneOf(v, at, "aspect", {"all", "stencil-only", "depth-only"});
    uint(v, at, "mipLevelCount");
    uint(v, at, "arrayLayerCount");
  }
  void command(const json& c, const std::string& at) {
    const json& op = field(c, at, "op");
    if (!op.is_string()) fail(at + "/op", "expected a string");
    std::string o = op.get<std::string>();
    if (o == "createBuffer")
      uint(c, at, "size"), uint(c, at, "usage"), create(c, at);
    else if (o == "createTexture") {
      const json& sz = field(c, at, "size");
      if (!sz.is_array() || sz.size() != 3) fail(at + "/size", "expected [width, height, layers]");
      uint(c, at, "mipLevelCount"), uint(c, at, "sampleCount"), uint(c, at, "usage");
      create(c, at);
    } else if (o == "createSampler" || o == "createShaderModule" || o == "createBindGroupLayout")
      create(c, at);
    else if (o == "createPipelineLayout") {
      const json& l = field(c, at, "bindGroupLayouts");
      if (!l.is_array()) fail(at + "/bindGroupLayouts", "expected an array");
      for (size_t i = 0; i < l.size(); ++i)
        if (!l[i].is_number_unsigned() || !ids.count(l[i].get<int64_t>()))
          fail(at + "/bindGroupLayouts/" + std::to_string(i), "unknown layout");
      create(c, at);
    } else if (o == "createRenderPipeline") {
      const json& layout = field(c, at, "layout");
      if (!(layout.is_string() && layout.get<std::string>() == "auto") &&
          !(layout.is_number_unsigned() && ids.count(layout.get<int64_t>())))
        fail(at + "/layout", "expected \"auto\" or a pipeline layout id");
      ref(field(c, at, "vertex"), at + "/vertex", "module");
      if (c.contains("fragment")) ref(c["fragment"], at + "/fragment", "module");
      create(c, at);
    } else if (o == "createBindGroup") {
      const json& l = field(c, at, "layout");
      if (l.contains("pipeline"))
        ref(l, at + "/layout", "pipeline"), uint(l, at + "/layout", "group");
      else
        ref(l, at + "/layout", "layout");
      const json& entries = field(c, at, "entries");
      if (!entries.is_array()) fail(at + "/entries", "expected an array");
      for (size_t i = 0; i < entries.size(); ++i) {
        std::string ea = at + "/entries/" + std::to_string(i);
        uint(entries[i], ea, "binding");
        if (entries[i].contains("buffer"))
          ref(entries[i], ea, "buffer");
        else if (entries[i].contains("sampler"))
          ref(entries[i], ea, "sampler");
        else
          view(field(entries[i], ea, "textureView"), ea + "/textureView");
      }
      create(c, at);
    } else if (o == "writeBuffer")
      ref(c, at, "buffer"), uint(c, at, "offset"), blob(c, at, "data");
    else if (o == "writeTexture")
      ref(c, at, "texture"), uint(c, at, "bytesPerRow"), blob(c, at, "data");
    else if (o == "submit") {
      ++sum.submits;
      const json& cmds = field(c, at, "commands");
      if (!cmds.is_array()) fail(at + "/commands", "expected an array");
      for (size_t i = 0; i < cmds.size(); ++i) {
        std::string ca = at + "/commands/" + std::to_string(i);
        oneOf(cmds[i], ca, "type", {"renderPass", "copyBufferToBuffer", "copyTextureToTexture"});
        if (cmds[i]["type"] != "renderPass") continue;
        const json& atts = field(cmds[i], ca, "colorAttachments");
        if (!atts.is_array()) fail(ca + "/colorAttachments", "expected an array");
        for (size_t k = 0; k < atts.size(); ++k)
          if (!atts[k].is_null())
            view(field(atts[k], ca + "/colorAttachments/" + std::to_string(k), "view"),
                 ca + "/colorAttachments/" + std::to_string(k) + "/view");
        const json& draws = field(cmds[i], ca, "draws");
        if (!draws.is_array()) fail(ca + "/draws", "expected an array");
        for (size_t k = 0; k < draws.size(); ++k) {
          std::string da = ca + "/draws/" + std::to_string(k);
          ref(draws[k], da, "pipeline");
          uint(draws[k], da, "count"), uint(draws[k], da, "instanceCount");
          const json& groups = field(draws[k], da, "bindGroups");
          if (!groups.is_array()) fail(da + "/bindGroups", "expected an array");
          for (size_t g = 0; g < groups.size(); ++g)
            ref(groups[g], da + "/bindGroups/" + std::to_string(g), "group");
          ++sum.draws;
        }
      }
    } else
      fail(at + "/op", "unknown operation '" + o + "'");
    ++sum.commands;
  }
};

} // namespace

TraceSummary readTrace(const std::string& text, uint64_t blobFileBytes) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {
    throw TraceError(std::string("trace: invalid JSON: ") + e.what());
  }
  Reader r{blobFileBytes, {}, {}};
  try {
    if (!doc.is_object() || doc.value("format", "") != "tessera-trace")
      r.fail("/format", "not a tessera trace");
    if (r.uint(doc, "", "version") != 1) r.fail("/version", "unsupported version");
    const json& cmds = r.field(doc, "", "commands");
    if (!cmds.is_array()) r.fail("/commands", "expected an array");
    for (size_t i = 0; i < cmds.size(); ++i) r.command(cmds[i], "/commands/" + std::to_string(i));
    const json& rb = r.field(doc, "", "readback");
    if (!rb.is_array()) r.fail("/readback", "expected an array");
    for (size_t i = 0; i < rb.size(); ++i)
      r.ref(rb[i], "/readback/" + std::to_string(i), "texture"), ++r.sum.readbacks;
  } catch (const json::exception& e) {
    throw TraceError(std::string("trace: ") + e.what()); // a type the checks above did not expect
  }
  r.sum.blobBytes = blobFileBytes;
  return r.sum;
}

} // namespace tessera
