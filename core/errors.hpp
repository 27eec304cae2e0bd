#pragma once
// Error types. InputError is bad user input (a scenario, an argument, a recording): the command
// line reports its message and exits with status 2. Anything else is an internal failure (1).

#include <stdexcept>
#include <string>

namespace wmsim {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace wmsim
