// Exit codes of the setloc command (docs/cli.md, "Exit codes").
#pragma once

#include "setloc/error.hpp"

namespace setloc::cli {

enum ExitCode : int {
  kExitOk = 0,
  kExitInternal = 1,
  kExitBadInput = 2,    // unusable input or arguments
  kExitIncomplete = 3,  // a resource limit was hit; partial results printed
};

// Unusable input is setloc::InvalidInput (setloc/error.hpp), whose message names the
// file, line or JSON path and what is wrong: exit code kExitBadInput.

}  // namespace setloc::cli
