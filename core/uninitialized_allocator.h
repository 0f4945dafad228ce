// An allocator whose resize() leaves new elements uninitialized, for large arrays whose every
// element is written before use: no zero fill, and the pages are first touched by the threads that
// fill them (the RBF octree's per-frame batches, a resampled grid's arrays).
#pragma once
#include <memory>
#include <new>
#include <utility>

namespace fcv {

template <class T>
struct UninitializedAllocator : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = UninitializedAllocator<U>;
  };
  UninitializedAllocator() = default;
  template <class U>
  UninitializedAllocator(const UninitializedAllocator<U>&) noexcept {}
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;  // default-initialized: no value written
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

}  // namespace fcv
