#pragma once
// Error types. InputError is bad user input (a scenario, an argument, a recording): the command
// line reports its message and exits with status 2. Anything else is a failure (1).

#include <stdexcept>
#include <string>

namespace wmsim {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Another live process holds the output (a run's folder, a sweep's): not bad input, so the
// command line exits with status 1, and a sweep's run that meets it fails with status 1.
class FolderBusy : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace wmsim
