// SHA-256 (FIPS 180-4), for output checksums in batch rendering.
#pragma once
#include <cstdint>
#include <string>

namespace tessera {

std::string sha256Hex(const void* data, size_t size);
std::string sha256File(const std::string& path); // "" if the file cannot be read

} // namespace tessera
