// A table whose entries are built when first asked for, from any thread. The thread that finds
// an entry empty builds and keeps it; one that finds it being built builds its own copy into
// the caller's scratch instead of waiting, so a build function must give the same value on
// every call (a pure function of the index). A build() that throws leaves its entry to be built
// again by each later call, into the scratch: slower, never wrong.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>

namespace setloc::locate_detail {

template <class T>
class LazyTable {
 public:
  explicit LazyTable(std::size_t size)
      : values_(new T[size]), state_(new std::atomic<std::uint8_t>[size]()) {}

  // Entry n, built by build() if no thread has kept it yet; *scratch holds it when another
  // thread is building the kept one. Const: the entries are a cache of build()'s values.
  template <class Build>
  const T& get(std::size_t n, const Build& build, T* scratch) const {
    std::atomic<std::uint8_t>& state = state_[n];
    if (state.load(std::memory_order_acquire) == kBuilt) return values_[n];
    std::uint8_t expected = kEmpty;
    if (state.compare_exchange_strong(expected, kBuilding, std::memory_order_acq_rel)) {
      values_[n] = build();
      state.store(kBuilt, std::memory_order_release);
      return values_[n];
    }
    if (expected == kBuilt) return values_[n];
    *scratch = build();
    return *scratch;
  }

  // Whether entry n is kept (for tests).
  bool kept(std::size_t n) const { return state_[n].load(std::memory_order_acquire) == kBuilt; }

 private:
  static constexpr std::uint8_t kEmpty = 0, kBuilding = 1, kBuilt = 2;
  std::unique_ptr<T[]> values_;
  std::unique_ptr<std::atomic<std::uint8_t>[]> state_;
};

}  // namespace setloc::locate_detail
