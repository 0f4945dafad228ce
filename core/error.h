// Errors that the fcv command maps to exit statuses (CONTRACT.md, "The command line"):
// InputError -> 2 (bad usage or bad input), CheckFailed -> 1 (a validation budget or regression).
#pragma once
#include <stdexcept>
#include <string>

namespace fcv {

// Bad input. The message names the file (and field or line) and what was expected.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A check the user asked for failed (error budget, regression threshold).
class CheckFailed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A peer whose program is not installed here (a browser, node modules): `fcv run` records the
// message (which names the install step) as the variant's failure; tests of that peer skip.
class PeerUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws InputError("<where>: <what>").
[[noreturn]] void fail_input(const std::string& where, const std::string& what);

}  // namespace fcv
