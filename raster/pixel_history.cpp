#include "raster/pixel_history.hpp"

#include "core/format.hpp"

#include <fmt/format.h>

namespace tessera {

std::string_view toString(FragmentFate f) {
  switch (f) {
  case FragmentFate::Written:
    return "written";
  case FragmentFate::DepthFailed:
    return "depth test failed";
  case FragmentFate::StencilFailed:
    return "stencil test failed";
  case FragmentFate::Discarded:
    return "discarded";
  case FragmentFate::WriteMasked:
    return "masked by writeMask";
  case FragmentFate::Culled:
    return "culled";
  case FragmentFate::Scissored:
    return "scissored";
  case FragmentFate::Clipped:
    return "outside the clip volume";
  }
  return "?";
}

// Kept out of line and side-effect visible so the call survives optimisation: `break
// tessera_debug_fragment` in gdb stops here, one frame above the shader call.
extern "C" [[gnu::noinline]] void tessera_debug_fragment(const FragmentDebugInfo* info) {
  asm volatile("" : : "r"(info) : "memory");
}

void PixelHistoryRecorder::beginPass(const std::string& label) {
  ++pass_;
  passLabel_ = label;
}

void PixelHistoryRecorder::endPass(const float* color, const float* depth) {
  PassAfter p;
  p.pass = pass_;
  p.label = passLabel_;
  if (color) p.hasColor = true, std::copy(color, color + 4, p.color);
  if (depth) p.hasDepth = true, p.depth = *depth;
  passes_.push_back(p);
}

void PixelHistoryRecorder::rejected(const DrawCommand& cmd, uint32_t draw, uint32_t primitiveId,
                                    FragmentFate fate) {
  PixelEvent e;
  e.pass = pass_;
  e.passLabel = passLabel_;
  e.draw = draw;
  e.primitiveId = primitiveId;
  e.drawLabel = cmd.label;
  e.pipeline = cmd.pipeline ? cmd.pipeline->label() : "";
  e.fate = fate;
  events_.push_back(std::move(e));
}

void PixelHistoryRecorder::stored(const float src[4], const float* dst, const float result[4],
                                  bool blended) {
  pendingBlend_ = blended;
  pendingResult = true;
  for (int c = 0; c < 4; ++c)
    pendingSrc_[c] = src[c], pendingDst_[c] = dst ? dst[c] : 0.0f, pendingResult_[c] = result[c];
}

namespace {
std::string v4(const float* v) {
  return fmt::format("({:.5g}, {:.5g}, {:.5g}, {:.5g})", v[0], v[1], v[2], v[3]);
}
std::string j4(const float* v) {
  return fmt::format("[{:.9g}, {:.9g}, {:.9g}, {:.9g}]", v[0], v[1], v[2], v[3]);
}
std::string jstr(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      o += fmt::format("\\u{:04x}", int(c));
      continue;
    }
    o += c;
  }
  return o + "\"";
}
} // namespace

std::string PixelHistoryRecorder::table() const {
  std::string s = fmt::format("pixel history of ({}, {}){}\n", x_, y_,
                              sample_ >= 0 ? fmt::format(" sample {}", sample_) : "");
  uint32_t pass = 0;
  auto passFooter = [&](uint32_t p) {
    for (auto& a : passes_)
      if (a.pass == p) {
        if (a.hasColor) s += fmt::format("    after the pass: colour {}\n", v4(a.color));
        if (a.hasDepth) s += fmt::format("    after the pass: depth {:.7g}\n", a.depth);
      }
  };
  for (auto& e : events_) {
    if (e.pass != pass) {
      if (pass) passFooter(pass);
      pass = e.pass;
      s += fmt::format("pass {} '{}'\n", e.pass, e.passLabel);
    }
    s += fmt::format("  draw {} '{}' (pipeline '{}') primitive {} sample {}: {}\n", e.draw,
                     e.drawLabel, e.pipeline, e.primitiveId, e.sample, toString(e.fate));
    if (!e.shaded) continue;
    s += fmt::format("    position {}\n", v4(e.position));
    for (size_t i = 0; i < e.inputs.size(); ++i)
      s += fmt::format("    input {} {}\n", i, v4(e.inputs[i].data()));
    s += fmt::format("    shader output @location(0) {}\n", v4(e.shaderOutput));
    if (e.depthTested)
      s += fmt::format("    depth: fragment {:.7g} vs stored {:.7g}\n", e.depth, e.storedDepth);
    if (e.blended)
      s += fmt::format("    blend: src {} dst {} -> stored {}\n", v4(e.blendSrc), v4(e.blendDst),
                       v4(e.result));
    else if (e.hasResult)
      s += fmt::format("    stored {}\n", v4(e.result));
  }
  if (pass) passFooter(pass);
  for (auto& a : passes_) {
    bool seen = false;
    for (auto& e : events_) seen |= e.pass == a.pass;
    if (!seen) {
      s += fmt::format("pass {} '{}': no fragment touched the pixel\n", a.pass, a.label);
      if (a.hasColor) s += fmt::format("    after the pass: colour {}\n", v4(a.color));
    }
  }
  return s;
}

std::string PixelHistoryRecorder::json() const {
  std::string s =
      fmt::format("{{\"x\": {}, \"y\": {}, \"sample\": {}, \"events\": [", x_, y_, sample_);
  for (size_t i = 0; i < events_.size(); ++i) {
    const auto& e = events_[i];
    s += fmt::format("{}\n  {{\"pass\": {}, \"passLabel\": {}, \"draw\": {}, \"drawLabel\": {}, "
                     "\"pipeline\": {}, \"primitive\": {}, "
                     "\"sample\": {}, \"fate\": {}, \"shaded\": {}",
                     i ? "," : "", e.pass, jstr(e.passLabel), e.draw, jstr(e.drawLabel),
                     jstr(e.pipeline), e.primitiveId, e.sample, jstr(std::string(toString(e.fate))),
                     e.shaded ? "true" : "false");
    if (e.shaded) {
      s += fmt::format(", \"position\": {}, \"output\": {}, \"inputs\": [", j4(e.position),
                       j4(e.shaderOutput));
      for (size_t k = 0; k < e.inputs.size(); ++k) s += (k ? ", " : "") + j4(e.inputs[k].data());
      s += "]";
      if (e.depthTested)
        s += fmt::format(", \"depth\": {:.9g}, \"storedDepth\": {:.9g}", e.depth, e.storedDepth);
      if (e.blended)
        s += fmt::format(", \"blend\": {{\"src\": {}, \"dst\": {}}}", j4(e.blendSrc),
                         j4(e.blendDst));
      if (e.hasResult) s += fmt::format(", \"stored\": {}", j4(e.result));
    }
    s += "}";
  }
  s += "\n], \"passes\": [";
  for (size_t i = 0; i < passes_.size(); ++i) {
    const auto& a = passes_[i];
    s += fmt::format("{}\n  {{\"pass\": {}, \"label\": {}", i ? "," : "", a.pass, jstr(a.label));
    if (a.hasColor) s += fmt::format(", \"color\": {}", j4(a.color));
    if (a.hasDepth) s += fmt::format(", \"depth\": {:.9g}", a.depth);
    s += "}";
  }
  return s + "\n]}\n";
}

} // namespace tessera
