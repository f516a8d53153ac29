#pragma once
// InputError: bad user input caught at a loading boundary (a file, a field, a flag).
// The message is already the one line a user sees: where, the value, and what was expected.
// The CLI prints it and exits with code 2.

#include <stdexcept>
#include <string>

namespace hapsim {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace hapsim
