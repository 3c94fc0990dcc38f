// Exit codes of the setloc command (docs/cli.md, "Exit codes").
#pragma once

#include <stdexcept>
#include <string>

namespace setloc::cli {

enum ExitCode : int {
  kExitOk = 0,
  kExitInternal = 1,
  kExitBadInput = 2,    // unusable input or arguments
  kExitIncomplete = 3,  // a resource limit was hit; partial results printed
};

// Unusable input: the message names the file, line or JSON path and what is wrong.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace setloc::cli
