// A reserve of memory given back when an allocation fails, for the unwinding after it: a
// destructor that allocates (nlohmann::json's keeps a stack of the children it destroys) and
// finds no room throws std::bad_alloc while another is in flight, and std::terminate ends the
// run with the batch's unwritten lines. The failure itself is still a std::bad_alloc.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

namespace setloc::cli {

inline constexpr std::size_t kMemoryReserve = std::size_t{512} << 10;

inline std::atomic<void*> memory_reserve{nullptr};

// The reserve taken (again) when there is room for it, after a failure freed it; whether it is
// held. The bytes are not touched: an address-space limit counts them, a resident-memory count
// does not.
inline bool restore_memory_reserve() {
  if (memory_reserve.load(std::memory_order_relaxed) != nullptr) return true;
  void* block = std::malloc(kMemoryReserve);
  if (block == nullptr) return false;
  void* none = nullptr;
  if (!memory_reserve.compare_exchange_strong(none, block)) std::free(block);
  return true;
}

// The new-handler: the reserve freed, and the allocation that found no room fails as it would
// have without a handler.
inline void release_memory_reserve() {
  std::free(memory_reserve.exchange(nullptr));
  throw std::bad_alloc();
}

// Before any thread starts: the handler, and the reserve.
inline void hold_memory_reserve() {
  std::set_new_handler(release_memory_reserve);
  restore_memory_reserve();
}

}  // namespace setloc::cli
