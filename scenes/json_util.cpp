#include "scenes/json_util.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <sys/stat.h>

namespace tessera::jsonu {

const json& member(const Ctx& c, const json& obj, const std::string& ptr, const char* key) {
  if (!obj.is_object()) c.fail(ptr, "expected an object");
  auto it = obj.find(key);
  if (it == obj.end()) c.fail(ptr, std::string("missing required property '") + key + "'");
  return *it;
}
const json* optional(const Ctx& c, const json& obj, const std::string& ptr, const char* key) {
  if (!obj.is_object()) c.fail(ptr, "expected an object");
  auto it = obj.find(key);
  return it == obj.end() ? nullptr : &*it;
}
const json& array(const Ctx& c, const json& v, const std::string& ptr) {
  if (!v.is_array()) c.fail(ptr, "expected an array");
  return v;
}
const json& object(const Ctx& c, const json& v, const std::string& ptr) {
  if (!v.is_object()) c.fail(ptr, "expected an object");
  return v;
}
uint64_t uinteger(const Ctx& c, const json& v, const std::string& ptr) {
  if (v.is_number_unsigned()) return v.get<uint64_t>();
  if (v.is_number_integer() && v.get<int64_t>() >= 0) return uint64_t(v.get<int64_t>());
  c.fail(ptr, "expected an unsigned integer");
}
double number(const Ctx& c, const json& v, const std::string& ptr) {
  if (!v.is_number()) c.fail(ptr, "expected a number");
  double d = v.get<double>();
  if (!std::isfinite(d)) c.fail(ptr, "expected a finite number");
  return d;
}
std::string string(const Ctx& c, const json& v, const std::string& ptr) {
  if (!v.is_string()) c.fail(ptr, "expected a string");
  return v.get<std::string>();
}
bool boolean(const Ctx& c, const json& v, const std::string& ptr) {
  if (!v.is_boolean()) c.fail(ptr, "expected true or false");
  return v.get<bool>();
}
void numbers(const Ctx& c, const json& v, const std::string& ptr, float* out, size_t n) {
  if (!v.is_array() || v.size() != n)
    c.fail(ptr, "expected an array of " + std::to_string(n) + " numbers");
  for (size_t i = 0; i < n; ++i) out[i] = float(number(c, v[i], at(ptr, i)));
}
uint64_t uintegerOr(const Ctx& c, const json& obj, const std::string& ptr, const char* key,
                    uint64_t def) {
  const json* v = optional(c, obj, ptr, key);
  return v ? uinteger(c, *v, at(ptr, key)) : def;
}
double numberOr(const Ctx& c, const json& obj, const std::string& ptr, const char* key,
                double def) {
  const json* v = optional(c, obj, ptr, key);
  return v ? number(c, *v, at(ptr, key)) : def;
}
void numbersOr(const Ctx& c, const json& obj, const std::string& ptr, const char* key, float* out,
               size_t n) {
  if (const json* v = optional(c, obj, ptr, key)) numbers(c, *v, at(ptr, key), out, n);
}

json parse(const Ctx& c, const std::string& text) {
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    // parse_error carries the byte offset ("at line 3, column 7"); out_of_range is a number
    // too large for any JSON number type (found by fuzzing).
    std::string what = e.what();
    auto pos = what.find("] ");
    throw LoadError(c.file +
                    ": invalid JSON: " + (pos == std::string::npos ? what : what.substr(pos + 2)));
  }
}

std::string readFile(const Ctx& c, const std::string& path, uint64_t maxBytes) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) throw LoadError(path + ": cannot open file");
  if (!S_ISREG(st.st_mode)) throw LoadError(path + ": not a regular file");
  if (uint64_t(st.st_size) > maxBytes)
    throw LoadError(path + ": file is " + std::to_string(st.st_size) +
                    " bytes, over the limit of " + std::to_string(maxBytes));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw LoadError(path + ": cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  (void)c;
  return ss.str();
}

} // namespace tessera::jsonu
