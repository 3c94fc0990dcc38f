// Eigen as setloc's public headers see it. The layout of a public type that holds a fixed-size
// Eigen matrix depends on Eigen's static alignment, which follows the compiler's flags (16 bytes by
// default, 32 under -mavx or -march=native); the library is built with 16, and its CMake targets
// define EIGEN_MAX_STATIC_ALIGN_BYTES=16 for every consumer. A translation unit that sees another
// alignment would read the library's structures at other offsets: it does not compile.
#pragma once

#include <Eigen/Core>

static_assert(EIGEN_MAX_STATIC_ALIGN_BYTES == 16,
              "setloc is built with EIGEN_MAX_STATIC_ALIGN_BYTES=16: define it so when compiling "
              "against setloc (its CMake targets do), whatever the -m flags");
