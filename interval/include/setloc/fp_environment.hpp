// The floating-point environment the guarantee needs on a thread (A3 in docs/guarantee.md):
// subnormals neither flushed to zero on output (FTZ) nor read as zero on input (DAZ). Any code in
// the process may have set them for its thread: a library built with -ffast-math sets both when
// it is loaded (crtfastmath), a Python extension among them. The library's guaranteed entry
// points (locate(), the set observer, every paving task on every thread) therefore run inside a
// GuaranteedFloatingPoint scope, which clears both for its lifetime and then sets again those the
// thread had set (nothing else of the control register is touched). Rounding modes need nothing:
// every outward step holds in each (A2).
#pragma once

#include <cstdint>

namespace setloc {

class GuaranteedFloatingPoint {
 public:
  GuaranteedFloatingPoint();
  ~GuaranteedFloatingPoint();
  GuaranteedFloatingPoint(const GuaranteedFloatingPoint&) = delete;
  GuaranteedFloatingPoint& operator=(const GuaranteedFloatingPoint&) = delete;

 private:
  std::uint64_t saved_ = 0;
  bool changed_ = false;
};

// Whether this thread flushes subnormals to zero or reads them as zero (FTZ or DAZ set).
bool subnormals_flushed();

}  // namespace setloc
