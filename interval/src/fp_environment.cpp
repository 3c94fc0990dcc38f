#include "setloc/fp_environment.hpp"

#if defined(__SSE2__)
#include <xmmintrin.h>
#endif

namespace setloc {
namespace {

#if defined(__SSE2__)
// MXCSR: bit 15 flush to zero, bit 6 denormals are zero.
constexpr std::uint64_t kFlushBits = (1u << 15) | (1u << 6);
std::uint64_t read_control() { return _mm_getcsr(); }
void write_control(std::uint64_t v) { _mm_setcsr(static_cast<unsigned>(v)); }
#elif defined(__aarch64__)
// FPCR: bit 24 flush to zero (inputs and outputs).
constexpr std::uint64_t kFlushBits = std::uint64_t{1} << 24;
std::uint64_t read_control() {
  std::uint64_t v;
  __asm__ __volatile__("mrs %0, fpcr" : "=r"(v));
  return v;
}
void write_control(std::uint64_t v) { __asm__ __volatile__("msr fpcr, %0" : : "r"(v)); }
#else
// No known control register: interval_self_check() is what tells (A3).
constexpr std::uint64_t kFlushBits = 0;
std::uint64_t read_control() { return 0; }
void write_control(std::uint64_t) {}
#endif

}  // namespace

GuaranteedFloatingPoint::GuaranteedFloatingPoint() : saved_(read_control()) {
  changed_ = (saved_ & kFlushBits) != 0;
  if (changed_) write_control(saved_ & ~kFlushBits);
}

// Only the flush bits go back: the exception flags raised in the scope, and anything else the
// scope's code set, stay as they are.
GuaranteedFloatingPoint::~GuaranteedFloatingPoint() {
  if (changed_) write_control(read_control() | (saved_ & kFlushBits));
}

bool subnormals_flushed() { return (read_control() & kFlushBits) != 0; }

}  // namespace setloc
