// Status returns at the plant's boundary: loading a data file either yields a value or a
// LoadError naming the file, the field and the reason (nothing is simulated on partial data).
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>

namespace dp::plant {

struct LoadError {
  std::string file;
  std::string field;
  std::string reason;
  /// The line of the field's value in the file (1-based); 0 where none is known (JSON files,
  /// values set in code or by an override, parse errors, which say their line in the reason).
  std::size_t line{0};

  /// "file:12: field 'waves.gamma': must be within 1..7" (without ":12" when line is 0).
  std::string message() const {
    return file + (line > 0 ? ":" + std::to_string(line) : std::string{}) + ": field '" +
           (field.empty() ? std::string("<root>") : field) + "': " + reason;
  }
};

// Thrown inside the loaders only; the public load_* functions turn it into a LoadError.
class FieldError : public std::runtime_error {
 public:
  FieldError(std::string field, std::string reason)
      : std::runtime_error(field + ": " + reason),
        field_(std::move(field)),
        reason_(std::move(reason)) {}
  const std::string& field() const { return field_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string field_;
  std::string reason_;
};

template <class T>
class LoadResult {
 public:
  LoadResult(T value) : v_(std::move(value)) {}          // NOLINT: implicit by design
  LoadResult(LoadError error) : v_(std::move(error)) {}  // NOLINT: implicit by design

  bool ok() const { return std::holds_alternative<T>(v_); }
  explicit operator bool() const { return ok(); }
  const T& value() const& { return std::get<T>(v_); }
  T& value() & { return std::get<T>(v_); }
  T&& value() && { return std::get<T>(std::move(v_)); }
  const LoadError& error() const { return std::get<LoadError>(v_); }

 private:
  std::variant<T, LoadError> v_;
};

}  // namespace dp::plant
