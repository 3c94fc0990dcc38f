// A reserve of address space given back when an allocation fails, for the unwinding after it: a
// destructor that allocates (nlohmann::json's keeps a stack of the children it destroys) and
// finds no room throws std::bad_alloc while another is in flight, and std::terminate ends the
// run with the batch's unwritten lines. The failure itself is still a std::bad_alloc. One reserve
// per thread, so that one thread cannot take back what another's failure freed for its own
// unwinding; mapped on its own, so that freeing it gives the address space back.
#pragma once

#include <sys/mman.h>

#include <cstddef>
#include <new>
#include <utility>

namespace setloc::cli {

inline constexpr std::size_t kMemoryReserve = std::size_t{512} << 10;

inline thread_local void* memory_reserve = nullptr;

// This thread's reserve taken (again) when there is room for it, after a failure freed it;
// whether it is held. The pages are not touched: an address-space limit counts them, a
// resident-memory count does not. Only where this thread is not unwinding.
inline bool restore_memory_reserve() {
  if (memory_reserve != nullptr) return true;
  void* block =
      ::mmap(nullptr, kMemoryReserve, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (block == MAP_FAILED) return false;
  memory_reserve = block;
  return true;
}

// The new-handler: this thread's reserve freed, and the allocation that found no room fails as it
// would have without a handler. (libstdc++'s nothrow new calls it too: a buffer allowed to fail,
// as std::stable_sort's, frees the reserve for nothing, to be taken back at the next scene.)
inline void release_memory_reserve() {
  if (void* block = std::exchange(memory_reserve, nullptr)) (void)::munmap(block, kMemoryReserve);
  throw std::bad_alloc();
}

// Before any thread starts: the handler, and the calling thread's reserve.
inline void hold_memory_reserve() {
  std::set_new_handler(release_memory_reserve);
  restore_memory_reserve();
}

}  // namespace setloc::cli
