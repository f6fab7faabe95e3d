#include "cli_util.hpp"

#include <cstdio>
#include <sstream>
#include <unistd.h>

namespace tessera::cli {

void parseSize(const std::string& text, uint32_t& w, uint32_t& h, const std::string& option) {
  unsigned long long a = 0, b = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%llu%c%llu%c", &a, &x, &b, &extra) != 3 ||
      (x != 'x' && x != 'X') || a == 0 || b == 0)
    throw UsageError(option + " must look like 1920x1080, got '" + text + "'");
  if (a > 0xFFFFFFFFull || b > 0xFFFFFFFFull)
    throw UsageError(option + " " + text + " is out of range");
  w = uint32_t(a), h = uint32_t(b);
}

void parsePixel(const std::string& text, int& x, int& y, int& sample) {
  sample = 0;
  char extra = 0;
  int n = std::sscanf(text.c_str(), "%d,%d,%d%c", &x, &y, &sample, &extra);
  if (n != 2 && n != 3)
    throw UsageError("pixel must look like X,Y or X,Y,SAMPLE, got '" + text + "'");
  if (x < 0 || y < 0 || sample < 0 || sample > 3)
    throw UsageError("pixel " + text + " is out of range");
}

bool stderrIsTerminal() { return isatty(fileno(stderr)) != 0; }

} // namespace tessera::cli
