// Two error channels: std::logic_error for programmer bugs (exit status 3), and these
// exceptions for everything a user can cause. The CLI maps them to exit statuses.
#pragma once

#include <stdexcept>
#include <string>

namespace maglev {

// Bad user input: a file, line, key or option is wrong. The message names which and why.
// The command line exits with status 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The job ran but did not succeed: a solver failed, a fit did not converge, no stabilising
// design exists, a regression was found. The message gives the reason. Exit status 1.
class SolverError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The caller asked the job to stop (Progress::SetInterruptCheck; Ctrl-C in the Python module).
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace maglev
