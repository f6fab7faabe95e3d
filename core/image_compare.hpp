// Image comparison with the metrics the conformance report uses: max absolute error, RMS, PSNR,
// and the share of pixels whose largest channel error exceeds 1/255 and 0.05. Also the public
// testing API for downstream unit tests: compare a rendered image with a golden file under a
// stated tolerance, writing the difference image and the metrics when it fails.
#pragma once
#include "core/image.hpp"

#include <string>

namespace tessera {

struct ImageDiff {
  double maxAbs = 0, rms = 0, psnr = 0; // over RGBA channels; PSNR with peak 1 (inf if equal)
  uint64_t pixels = 0, over1of255 = 0, over0p05 = 0;
  uint32_t worstX = 0, worstY = 0;
  double fractionOver1of255() const { return pixels ? double(over1of255) / pixels : 0; }
  double fractionOver0p05() const { return pixels ? double(over0p05) / pixels : 0; }
  std::string summary() const;
};

struct Tolerance {
  double maxAbs = 1.0 / 255.0 + 1e-6; // default: within one 8-bit step everywhere
  double minPsnr = 0;                 // dB; 0 = not checked
  double maxFractionOver1of255 = 1.0;
  double maxFractionOver0p05 = 1.0;
  bool accepts(const ImageDiff& d) const {
    return d.maxAbs <= maxAbs && d.psnr >= minPsnr &&
           d.fractionOver1of255() <= maxFractionOver1of255 &&
           d.fractionOver0p05() <= maxFractionOver0p05;
  }
  std::string describe() const;
};

// Throws std::invalid_argument when sizes differ. Values are clamped to [0, 1] before comparing
// unless `clamp` is false (HDR comparisons).
ImageDiff compareImages(const Image& actual, const Image& expected, bool clamp = true);
// |actual - expected| per channel, scaled by `gain`, alpha 1, for viewing.
Image differenceImage(const Image& actual, const Image& expected, float gain = 8.0f);

struct GoldenResult {
  bool passed = false;
  ImageDiff diff;
  std::string message; // one line: the metrics and, on failure, where the artifacts went
};
// Compares `actual` with the golden image file. On failure writes <artifactStem>.actual.png,
// <artifactStem>.diff.png and <artifactStem>.txt (metrics). A missing golden fails with a clear
// message (goldens come from an independent source such as Dawn, never from this function).
GoldenResult compareWithGolden(const Image& actual, const std::string& goldenPath,
                               const Tolerance& tol, const std::string& artifactStem);

} // namespace tessera
