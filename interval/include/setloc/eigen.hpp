// Eigen as setloc's public headers see it. The layout of a public type that holds a fixed-size
// Eigen matrix depends on Eigen's static alignment, which follows the compiler's flags (16 bytes by
// default, 32 under -mavx or -march=native, 64 under AVX-512). The library is built with the
// alignment that setloc/eigen_alignment.hpp records, and its CMake targets define
// EIGEN_MAX_STATIC_ALIGN_BYTES to it for every consumer. A translation unit that sees another
// alignment would read the library's structures at other offsets: it does not compile.
#pragma once

#include <Eigen/Core>

#include "setloc/eigen_alignment.hpp"

static_assert(
    EIGEN_MAX_STATIC_ALIGN_BYTES == SETLOC_EIGEN_STATIC_ALIGN_BYTES,
    "setloc was built with the EIGEN_MAX_STATIC_ALIGN_BYTES that setloc/eigen_alignment.hpp "
    "records: define it so when compiling against setloc (its CMake targets do), whatever "
    "the -m flags, or build setloc with the flags of this code");
