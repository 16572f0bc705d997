#pragma once
// Errors that reach the user. InputError = the user's input is wrong (exit code 2);
// anything else derived from std::exception is an internal or environment failure (exit code 1).
#include <stdexcept>
#include <string>

namespace binsynth {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace binsynth
