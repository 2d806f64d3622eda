// The one convention for recoverable failures in common/, proto/ and client/ (and the
// server's configuration and start-up): a function that can fail for a reason a person
// must read returns Expected<T> (a T, or the reason) or Status (= Expected<void>: nothing,
// or the reason). The reason is a sentence for people, naming what failed ("--box expects
// finite numbers, got 'x'", "world.textproto: line 3: unknown field"); callers that add
// context prefix it (Prefixed). Internal invariants are assertions, not Status.
//
// Why this shape: it is the subset of C++23's std::expected<T, std::string> the project
// uses (has_value / operator bool, *, ->, value(), error(); failure built with
// Unexpected), so moving to the standard type when the toolchain allows is a rename.
// The three shapes it replaces (optional<string> where "engaged" meant failure, "" meaning
// success, bool + a std::string* out-parameter) each let a caller forget the reason or
// read it backwards; [[nodiscard]] makes ignoring a failure a compile error under -Werror.
//
// Thread safety: plain values; no shared state.
#pragma once

#include <cassert>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

namespace cave {

// The failure side of an Expected: the reason, for people.
class Unexpected {
 public:
  explicit Unexpected(std::string reason) : reason_(std::move(reason)) {}
  const std::string& reason() const& { return reason_; }
  std::string&& reason() && { return std::move(reason_); }

 private:
  std::string reason_;
};

template <class T>
class [[nodiscard]] Expected {
 public:
  Expected(T value) : v_(std::in_place_index<0>, std::move(value)) {}  // NOLINT: implicit
  Expected(Unexpected failure)                                         // NOLINT: implicit
      : v_(std::in_place_index<1>, std::move(failure).reason()) {}

  bool has_value() const { return v_.index() == 0; }
  explicit operator bool() const { return has_value(); }

  // The value; calling these on a failure is a programming error (asserted).
  T& value() & {
    assert(has_value());
    return std::get<0>(v_);
  }
  const T& value() const& {
    assert(has_value());
    return std::get<0>(v_);
  }
  T&& value() && {
    assert(has_value());
    return std::get<0>(std::move(v_));
  }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T&& operator*() && { return std::move(*this).value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }

  // The reason; calling it on a success is a programming error (asserted).
  const std::string& error() const {
    assert(!has_value());
    return std::get<1>(v_);
  }

 private:
  std::variant<T, std::string> v_;
};

// Success with nothing to return, or the reason.
template <>
class [[nodiscard]] Expected<void> {
 public:
  Expected() = default;
  Expected(Unexpected failure) : failed_(true), reason_(std::move(failure).reason()) {}  // NOLINT

  bool has_value() const { return !failed_; }
  explicit operator bool() const { return has_value(); }
  const std::string& error() const {
    assert(failed_);
    return reason_;
  }

 private:
  bool failed_ = false;
  std::string reason_;
};

using Status = Expected<void>;

// Success, for symmetry with Unexpected at return sites.
inline Status OkStatus() {
  return Status();
}

// `failure`'s reason with `context` in front ("context: reason"), for a caller that
// knows where the failure happened. Precondition: `failure` failed (asserted).
template <class T>
Unexpected Prefixed(std::string_view context, const Expected<T>& failure) {
  return Unexpected(std::string(context) + ": " + failure.error());
}

// Stores the value of `source` in *out and succeeds, or fails with its reason (leaving
// *out alone): for reading several fallible values into a struct and stopping at the
// first failure.
template <class T>
Status Assign(Expected<T> source, T* out) {
  if (!source) return Unexpected(source.error());
  *out = *std::move(source);
  return OkStatus();
}

}  // namespace cave
