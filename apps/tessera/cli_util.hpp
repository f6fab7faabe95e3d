// Small helpers shared by the tessera subcommands.
#pragma once
#include <cstdint>
#include <stdexcept>
#include <string>

namespace tessera::cli {

// A user-facing input problem: printed as one line "tessera: <what>", exit code 1.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// A usage problem (bad flag value): exit code 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Parses "WxH" (e.g. 1920x1080); throws UsageError naming the option the text came from.
void parseSize(const std::string& text, uint32_t& width, uint32_t& height,
               const std::string& option = "--size");
// Parses "X,Y" or "X,Y,S"; throws UsageError.
void parsePixel(const std::string& text, int& x, int& y, int& sample);
bool stderrIsTerminal();

} // namespace tessera::cli
