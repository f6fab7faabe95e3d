#include "passes/frame_settings.hpp"

#include <sstream>
#include <stdexcept>

namespace tessera {

Effects parseEffects(const std::string& list) {
  Effects e;
  if (list.empty() || list == "none") return e;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item == "ssao")
      e.ssao = true;
    else if (item == "ssr")
      e.ssr = true;
    else if (item == "bloom")
      e.bloom = true;
    else if (item == "tonemap")
      e.tonemap = true;
    else if (item == "grade")
      e.grade = true;
    else if (item == "fxaa")
      e.fxaa = true;
    else
      throw std::invalid_argument("unknown effect '" + item +
                                  "' (known: ssao, ssr, bloom, tonemap, grade, fxaa, none)");
  }
  return e;
}

std::string toString(const Effects& e) {
  std::string s;
  auto add = [&](bool on, const char* n) {
    if (on) s += (s.empty() ? "" : ",") + std::string(n);
  };
  add(e.ssao, "ssao"), add(e.ssr, "ssr"), add(e.bloom, "bloom"), add(e.tonemap, "tonemap"),
      add(e.grade, "grade"), add(e.fxaa, "fxaa");
  return s.empty() ? "none" : s;
}

} // namespace tessera

namespace tessera {

void checkFrameLimits(const FrameSettings& s, const FrameLimits& l) {
  if (s.width == 0 || s.height == 0) throw std::invalid_argument("frame size must be at least 1x1");
  if (s.width > l.maxDimension || s.height > l.maxDimension)
    throw std::invalid_argument("frame size " + std::to_string(s.width) + "x" +
                                std::to_string(s.height) + " exceeds the maximum dimension " +
                                std::to_string(l.maxDimension));
  if (uint64_t(s.width) * s.height > l.maxPixels)
    throw std::invalid_argument("frame size " + std::to_string(s.width) + "x" +
                                std::to_string(s.height) + " exceeds the pixel limit " +
                                std::to_string(l.maxPixels));
  if (s.msaa != 1 && s.msaa != 4) throw std::invalid_argument("msaa must be 1 or 4");
}

} // namespace tessera
