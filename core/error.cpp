#include "core/error.hpp"

#include <algorithm>
#include <cstdio>

namespace tessera {

std::optional<Error> ErrorSink::popErrorScope() {
  if (scopes_.empty()) throw std::logic_error("popErrorScope: the error scope stack is empty");
  auto e = std::move(scopes_.back().error);
  scopes_.pop_back();
  return e;
}

void ErrorSink::report(ErrorType type, std::string message) {
  for (auto it = scopes_.rbegin(); it != scopes_.rend(); ++it) {
    if (it->filter != type) continue;
    if (!it->error) it->error = Error{type, std::move(message)};
    return;
  }
  if (uncaptured_) {
    uncaptured_(Error{type, std::move(message)});
    return;
  }
  if (type == ErrorType::OutOfMemory) throw OutOfMemoryError(message);
  if (type == ErrorType::Validation) throw ValidationError(message);
  throw GpuError(type, message);
}

void ErrorSink::warnOnce(const std::string& code, const std::string& subject,
                         const std::string& message) {
  std::string key = code + "\x1f" + subject;
  if (std::find(warned_.begin(), warned_.end(), key) != warned_.end()) return;
  warned_.push_back(key);
  Warning w{code, message};
  warnings_.push_back(w);
  if (warning_)
    warning_(w);
  else
    std::fprintf(stderr, "tessera warning [%s]: %s\n", code.c_str(), message.c_str());
}

} // namespace tessera
