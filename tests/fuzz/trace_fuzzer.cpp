// libFuzzer target: the trace reader (core/trace_reader.hpp).
#include "core/trace_reader.hpp"

#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    tessera::readTrace(std::string(reinterpret_cast<const char*>(data), size), 1 << 20);
  } catch (const tessera::TraceError&) {
  }
  return 0;
}
