// For tests that check what a failure says: the reason an Expected or Status failed, or
// "" if it succeeded, so that one assertion covers both "it failed" and "it says why".
#pragma once

#include <string>

#include "common/base/expected.h"

namespace cave::testing {

template <class T>
std::string FailureReason(const Expected<T>& result) {
  return result ? std::string() : result.error();
}

}  // namespace cave::testing
