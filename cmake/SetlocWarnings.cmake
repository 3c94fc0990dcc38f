# Flags for the project's own targets: warnings as errors, and the floating
# point model the interval guarantee is proven under (no contraction into FMA,
# no fast-math, SSE2 doubles).
function(setloc_target_defaults target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Werror
                           -Wno-error=deprecated-declarations)
    target_compile_options(${target} PUBLIC -ffp-contract=off -fno-fast-math)
  endif()
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12 reports -Wrestrict on std::string concatenation at -O3 (GCC bug 105329).
    # -Wno-psabi: GCC notes that passing 32-byte vectors by value changed ABI in GCC 4.6; the
    # planar lane kernels that do so are inline or file-local, so no such call crosses a
    # library boundary.
    target_compile_options(${target} PRIVATE -Wno-restrict -Wno-psabi)
  endif()
  if(SETLOC_SANITIZE)
    target_compile_options(${target} PUBLIC -fsanitize=address,undefined
                           -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
    target_link_options(${target} PUBLIC -fsanitize=address,undefined)
  endif()
endfunction()
