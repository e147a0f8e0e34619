// Errors are values: every operation that can fail returns Result<T> (or Status),
// never throws across a layer boundary and never half-changes its target.
#pragma once
#include <optional>
#include <string>
#include <utility>

namespace bl {

struct Status {
  std::string error;  // empty = success
  bool ok() const { return error.empty(); }
  static Status success() { return {}; }
  static Status fail(std::string msg) { return Status{std::move(msg)}; }
};

template <class T>
class Result {
 public:
  Result(T value) : value_(std::move(value)) {}
  Result(Status failure) : error_(std::move(failure.error)) {}
  static Result fail(std::string msg) { return Result(Status::fail(std::move(msg))); }
  bool ok() const { return value_.has_value(); }
  const std::string& error() const { return error_; }
  T& value() { return *value_; }
  const T& value() const { return *value_; }
  T* operator->() { return &*value_; }
  const T* operator->() const { return &*value_; }
  T& operator*() { return *value_; }

 private:
  std::optional<T> value_;
  std::string error_;
};

}  // namespace bl
