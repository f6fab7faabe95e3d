// A Catch2 (v2) matcher over compareWithGolden, for downstream unit tests:
//
//   #include <catch2/catch.hpp>
//   #include <core/testing/golden_matcher.hpp>
//
//   TEST_CASE("my renderer draws the logo") {
//     auto device = tessera::createDevice();
//     tessera::Image img = renderLogo(*device);              // your frame, read back
//     tessera::Tolerance tol;                                 // within 1/255 everywhere
//     tol.maxFractionOver1of255 = 0.001;                      // ...or allow rare rounding edges
//     REQUIRE_THAT(img, tessera::testing::MatchesGolden("golden/logo.png", tol));
//   }
//
// On failure the message carries the metrics, and <build>/golden-failures/logo.{actual,diff}.png
// and .txt are written next to the test binary's working directory.
#pragma once
#include "core/image_compare.hpp"

#include <catch2/catch.hpp>
#include <filesystem>

namespace tessera::testing {

class GoldenMatcher : public Catch::MatcherBase<Image> {
public:
  GoldenMatcher(std::string golden, Tolerance tol, std::string artifactDir)
      : golden_(std::move(golden)), tol_(tol), dir_(std::move(artifactDir)) {}
  bool match(const Image& img) const override {
    std::string stem =
        (std::filesystem::path(dir_) / std::filesystem::path(golden_).stem()).string();
    result_ = compareWithGolden(img, golden_, tol_, stem);
    return result_.passed;
  }
  std::string describe() const override {
    return "matches golden " + golden_ + " (" + result_.message + ")";
  }

private:
  std::string golden_;
  Tolerance tol_;
  std::string dir_;
  mutable GoldenResult result_;
};

inline GoldenMatcher MatchesGolden(std::string golden, Tolerance tol = {},
                                   std::string artifactDir = "golden-failures") {
  return GoldenMatcher(std::move(golden), tol, std::move(artifactDir));
}

} // namespace tessera::testing
