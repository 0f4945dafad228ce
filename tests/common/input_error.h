// Shared by the test executables: the message of the InputError a callable throws.
#pragma once
#include "core/error.h"

#include <gtest/gtest.h>

#include <string>

namespace fcv {

// Message of the InputError thrown by f; fails the test (and returns "") if none is thrown.
template <class F>
std::string input_error(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError";
  return "";
}

}  // namespace fcv
