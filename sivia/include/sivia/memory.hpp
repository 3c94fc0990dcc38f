// Large box lists on transparent huge pages. Writing a page for the first time costs a page
// fault; on some virtual machines (this project's CI among them) 4 KiB faults are so dear that
// filling a large fresh list is many times slower than on 2 MiB pages (figures: docs/sivia.md).
// Linux backs a range with huge pages on its first write when the range is advised
// MADV_HUGEPAGE (THP in "madvise" mode) or always (THP "always"); the advice changes neither
// contents nor ownership, so it is safe on any memory the caller owns and a no-op elsewhere.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace setloc::sivia {

// Advises the whole 2 MiB pages inside [p, p + bytes) for huge pages; does nothing where the
// system has no such advice, or where the call fails (it is advice).
inline void advise_huge_pages(const void* p, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHuge = std::uintptr_t{1} << 21;
  const auto at = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t begin = (at + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t end = (at + bytes) & ~(kHuge - 1);
  if (end > begin) (void)::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)p;
  (void)bytes;
#endif
}

// Gives v room for `capacity` elements (no less than it holds), with the advice given before the
// new storage is first written: std::vector::reserve would copy the old elements first, and a
// 2 MiB range already written in 4 KiB pages no longer takes a huge page.
template <class T>
void reserve_on_huge_pages(std::vector<T>* v, std::size_t capacity) {
  if (capacity <= v->capacity()) return;
  std::vector<T> bigger;
  bigger.reserve(capacity);
  advise_huge_pages(bigger.data(), capacity * sizeof(T));
  bigger.insert(bigger.end(), v->begin(), v->end());
  v->swap(bigger);
}

}  // namespace setloc::sivia
