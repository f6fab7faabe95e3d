// WebGPU's error model: errors go to the innermost matching error scope, else to the uncaptured-
// error callback; with neither, the C++ default throws a typed exception so misuse never passes
// silently.
#pragma once
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace tessera {

enum class ErrorFilter { Validation, OutOfMemory, Internal };
using ErrorType = ErrorFilter;

struct Error {
  ErrorType type;
  std::string message;
};

class GpuError : public std::runtime_error {
public:
  GpuError(ErrorType type, const std::string& message) : std::runtime_error(message), type(type) {}
  ErrorType type;
};
class ValidationError : public GpuError {
public:
  explicit ValidationError(const std::string& m) : GpuError(ErrorType::Validation, m) {}
};
class OutOfMemoryError : public GpuError {
public:
  explicit OutOfMemoryError(const std::string& m) : GpuError(ErrorType::OutOfMemory, m) {}
};

// Non-fatal diagnostics for mistakes WebGPU allows (e.g. a normal map bound as -srgb).
struct Warning {
  std::string code; // stable identifier for tests, e.g. "srgb-data-texture"
  std::string message;
};

class ErrorSink {
public:
  void pushErrorScope(ErrorFilter filter) { scopes_.push_back({filter, std::nullopt}); }
  // Returns the first error captured by the innermost scope; throws if no scope is open (the
  // spec rejects the promise with OperationError).
  std::optional<Error> popErrorScope();
  void setUncapturedErrorCallback(std::function<void(const Error&)> cb) {
    uncaptured_ = std::move(cb);
  }
  void report(ErrorType type, std::string message);

  void setWarningCallback(std::function<void(const Warning&)> cb) { warning_ = std::move(cb); }
  // Warns once per code+subject, so a per-frame mistake does not flood the log.
  void warnOnce(const std::string& code, const std::string& subject, const std::string& message);
  const std::vector<Warning>& warnings() const { return warnings_; }

private:
  struct Scope {
    ErrorFilter filter;
    std::optional<Error> error;
  };
  std::vector<Scope> scopes_;
  std::function<void(const Error&)> uncaptured_;
  std::function<void(const Warning&)> warning_;
  std::vector<Warning> warnings_;
  std::vector<std::string> warned_;
};

} // namespace tessera
