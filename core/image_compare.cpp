#include "core/image_compare.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <stdexcept>

namespace tessera {

std::string ImageDiff::summary() const {
  return fmt::format("max abs {:.5f}, RMS {:.6f}, PSNR {:.2f} dB, {:.4f}% pixels > 1/255, {:.4f}% "
                     "> 0.05 (worst at {},{})",
                     maxAbs, rms, psnr, 100 * fractionOver1of255(), 100 * fractionOver0p05(),
                     worstX, worstY);
}

std::string Tolerance::describe() const {
  std::string s = fmt::format("max abs <= {:.5f}", maxAbs);
  if (minPsnr > 0) s += fmt::format(", PSNR >= {:.1f} dB", minPsnr);
  if (maxFractionOver1of255 < 1)
    s += fmt::format(", <= {:.3f}% pixels > 1/255", 100 * maxFractionOver1of255);
  if (maxFractionOver0p05 < 1)
    s += fmt::format(", <= {:.3f}% pixels > 0.05", 100 * maxFractionOver0p05);
  return s;
}

ImageDiff compareImages(const Image& a, const Image& e, bool clamp) {
  if (a.width != e.width || a.height != e.height)
    throw std::invalid_argument(
        fmt::format("image sizes differ: {}x{} vs {}x{}", a.width, a.height, e.width, e.height));
  ImageDiff d;
  d.pixels = uint64_t(a.width) * a.height;
  double sum2 = 0;
  for (uint32_t y = 0; y < a.height; ++y)
    for (uint32_t x = 0; x < a.width; ++x) {
      double worst = 0;
      for (int c = 0; c < 4; ++c) {
        double va = a.pixel(x, y)[c], ve = e.pixel(x, y)[c];
        if (clamp) va = std::clamp(va, 0.0, 1.0), ve = std::clamp(ve, 0.0, 1.0);
        double diff =
            std::isnan(va) != std::isnan(ve) ? 1e9 : (std::isnan(va) ? 0.0 : std::fabs(va - ve));
        worst = std::max(worst, diff);
        sum2 += diff * diff;
      }
      if (worst > d.maxAbs) d.maxAbs = worst, d.worstX = x, d.worstY = y;
      d.over1of255 += worst > 1.0 / 255.0 + 1e-6;
      d.over0p05 += worst > 0.05;
    }
  d.rms = std::sqrt(sum2 / (4.0 * double(std::max<uint64_t>(d.pixels, 1))));
  d.psnr = d.rms > 0 ? 20.0 * std::log10(1.0 / d.rms) : INFINITY;
  return d;
}

Image differenceImage(const Image& a, const Image& e, float gain) {
  Image d;
  d.width = a.width, d.height = a.height;
  d.rgba.resize(a.rgba.size());
  for (size_t i = 0; i < a.rgba.size(); ++i)
    d.rgba[i] = i % 4 == 3 ? 1.0f : std::min(1.0f, std::fabs(a.rgba[i] - e.rgba[i]) * gain);
  return d;
}

GoldenResult compareWithGolden(const Image& actual, const std::string& goldenPath,
                               const Tolerance& tol, const std::string& stem) {
  GoldenResult r;
  if (!std::filesystem::exists(goldenPath)) {
    r.message = "golden image " + goldenPath + " does not exist";
    return r;
  }
  Image golden = readImage(goldenPath);
  if (golden.width != actual.width || golden.height != actual.height) {
    r.message = fmt::format("{}: size {}x{} differs from the rendered {}x{}", goldenPath,
                            golden.width, golden.height, actual.width, actual.height);
    return r;
  }
  r.diff = compareImages(actual, golden);
  r.passed = tol.accepts(r.diff);
  r.message = r.diff.summary() + "; tolerance: " + tol.describe();
  if (!r.passed && !stem.empty()) {
    std::filesystem::path dir = std::filesystem::path(stem).parent_path();
    if (!dir.empty()) std::filesystem::create_directories(dir);
    writeImage(stem + ".actual.png", actual);
    writeImage(stem + ".diff.png", differenceImage(actual, golden));
    std::ofstream(stem + ".txt") << goldenPath << "\n" << r.message << "\n";
    r.message += "; wrote " + stem + ".actual.png, .diff.png, .txt";
  }
  return r;
}

} // namespace tessera
