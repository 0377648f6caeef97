// Assertions on errors: the message of the fathom::InputError (OutputError,
// std::invalid_argument) a call throws, and "this message contains that".
#ifndef FATHOM_TESTS_SUPPORT_EXPECT_ERROR_H_
#define FATHOM_TESTS_SUPPORT_EXPECT_ERROR_H_

#include <gtest/gtest.h>

#include <exception>
#include <functional>
#include <stdexcept>
#include <string>

#include "sim/error.h"

namespace fathom::testing {

// The message of the exception of type E (named `name` in failures) that `f`
// throws; a test failure if it throws something else or nothing.
template <class E>
std::string ErrorOf(const std::function<void()>& f, const char* name) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected " << name << ", got another exception: " << e.what();
    return e.what();
  }
  ADD_FAILURE() << "expected " << name << ", nothing thrown";
  return "";
}

inline std::string InputErrorOf(const std::function<void()>& f) { return ErrorOf<InputError>(f, "fathom::InputError"); }
// A write that failed (sim/error.h, exit code 5).
inline std::string OutputErrorOf(const std::function<void()>& f) {
  return ErrorOf<OutputError>(f, "fathom::OutputError");
}

// The message of the std::invalid_argument `f` throws; a test failure if none.
inline std::string InvalidArgumentOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected std::invalid_argument";
  return "";
}

}  // namespace fathom::testing

// Evaluates each argument once.
#define EXPECT_CONTAINS(haystack, needle)                                                 \
  do {                                                                                    \
    const std::string h_ = (haystack), n_ = (needle);                                     \
    EXPECT_NE(h_.find(n_), std::string::npos) << "'" << h_ << "' lacks '" << n_ << "'"; \
  } while (0)

#endif  // FATHOM_TESTS_SUPPORT_EXPECT_ERROR_H_
