// Status and StatusOr: how every fallible call in vdpm reports failure. A
// failed Status carries one human-readable line naming the problem (no
// trailing newline), suitable for printing as-is.
#pragma once

#include <optional>
#include <string>
#include <utility>

namespace vdpm {

// Text from a file (a material name, a path) as a message prints it:
// control characters (line breaks, terminal escapes an untrusted file
// could plant) become '?', so that one message stays one line.
inline std::string Printable(std::string text) {
  for (char& c : text)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  return text;
}

class Status {
 public:
  Status() = default;
  static Status Error(std::string message) { return Status(std::move(message)); }
  bool ok() const { return !failed_; }
  const std::string& message() const { return message_; }
  // Prefixes the message with where it happened: "base chunk 3: " + message.
  Status Context(const std::string& where) const {
    return ok() ? *this : Status(where + ": " + message_);
  }

 private:
  explicit Status(std::string message) : failed_(true), message_(std::move(message)) {}
  bool failed_ = false;
  std::string message_;
};

template <typename T>
class StatusOr {
 public:
  StatusOr(Status status) : status_(std::move(status)) {}  // NOLINT: implicit by design
  StatusOr(T value) : value_(std::move(value)) {}          // NOLINT
  bool ok() const { return status_.ok(); }
  const Status& status() const { return status_; }
  T& value() & { return *value_; }
  const T& value() const& { return *value_; }
  T&& value() && { return std::move(*value_); }
  T& operator*() { return *value_; }
  const T& operator*() const { return *value_; }
  T* operator->() { return &*value_; }
  const T* operator->() const { return &*value_; }

 private:
  Status status_;
  std::optional<T> value_;
};

#define VDPM_RETURN_IF_ERROR(expr)        \
  do {                                    \
    ::vdpm::Status vdpm_status_ = (expr); \
    if (!vdpm_status_.ok()) return vdpm_status_; \
  } while (0)

}  // namespace vdpm
