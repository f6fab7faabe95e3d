// Reads a trace (docs/trace-format.md) back and checks it: every command known, every field of
// the right type, every object reference to an object created earlier, every blob inside the
// blob file, every enum string one WebGPU defines. Throws TraceError naming the JSON location.
#pragma once
#include <cstdint>
#include <stdexcept>
#include <string>

namespace tessera {

struct TraceError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct TraceSummary {
  uint64_t commands = 0, objects = 0, submits = 0, draws = 0, readbacks = 0, blobBytes = 0;
};

TraceSummary readTrace(const std::string& json, uint64_t blobFileBytes);

} // namespace tessera
