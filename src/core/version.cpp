#include "setloc/version.hpp"

// The project's version, from project(VERSION) in the top CMakeLists.txt (src/CMakeLists.txt).
#ifndef SETLOC_VERSION
#error "SETLOC_VERSION is set by the build (src/CMakeLists.txt)"
#endif

namespace setloc {

const char* version() { return SETLOC_VERSION; }

}  // namespace setloc
