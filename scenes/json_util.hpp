// Checked access to JSON documents: every failure names the file and the JSON pointer of the
// offending value ("scene.gltf: /accessors/3/count: expected an unsigned integer").
#pragma once
#include "scenes/scene_loader.hpp"

#include <nlohmann/json.hpp>
#include <string>

namespace tessera::jsonu {

using nlohmann::json;

struct Ctx {
  std::string file;
  [[noreturn]] void fail(const std::string& pointer, const std::string& what) const {
    throw LoadError(file + ": " + (pointer.empty() ? "/" : pointer) + ": " + what);
  }
};

inline std::string at(const std::string& ptr, const std::string& key) { return ptr + "/" + key; }
inline std::string at(const std::string& ptr, size_t index) {
  return ptr + "/" + std::to_string(index);
}

const json& member(const Ctx& c, const json& obj, const std::string& ptr,
                   const char* key); // required
const json* optional(const Ctx& c, const json& obj, const std::string& ptr, const char* key);
const json& array(const Ctx& c, const json& v, const std::string& ptr);
const json& object(const Ctx& c, const json& v, const std::string& ptr);
uint64_t uinteger(const Ctx& c, const json& v, const std::string& ptr);
double number(const Ctx& c, const json& v, const std::string& ptr);
std::string string(const Ctx& c, const json& v, const std::string& ptr);
bool boolean(const Ctx& c, const json& v, const std::string& ptr);
// Fixed-length numeric array (e.g. a vec3): "expected an array of 3 numbers".
void numbers(const Ctx& c, const json& v, const std::string& ptr, float* out, size_t n);

uint64_t uintegerOr(const Ctx& c, const json& obj, const std::string& ptr, const char* key,
                    uint64_t def);
double numberOr(const Ctx& c, const json& obj, const std::string& ptr, const char* key, double def);
void numbersOr(const Ctx& c, const json& obj, const std::string& ptr, const char* key, float* out,
               size_t n);

json parse(const Ctx& c, const std::string& text);
std::string readFile(const Ctx& c, const std::string& path, uint64_t maxBytes);

} // namespace tessera::jsonu
