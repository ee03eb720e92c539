#pragma once
#include <stdexcept>
#include <string>

namespace onion {

// Bad input: the message already names the file, the key, the value and what is allowed.
// Caught once in main, printed as one line, exit code 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A numerical failure inside the step loop (NaN, u <= 0, crossing shells, solver failure).
// The message names the step, the time, the shell and the offending values.
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace onion
