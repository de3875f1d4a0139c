// Memory for the few big buffers a read fills at once (the analog levels'
// first window, 4 MB, is one). The first touch of a 4 KiB page is
// a page fault, and on the virtual machines CI runs on one costs about
// 10 µs: a 4 MB buffer took 10 ms to fill, a third of reading a 10 MB
// record. Asked for transparent huge pages, the kernel maps 2 MiB at a
// fault instead (0.3 ms for the 4 MB). Where it has none, or declines,
// the memory is ordinary; nothing else changes.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_BASE
#include "servoscope/base/stage.hpp"
#include <cstddef>
#include <new>

namespace servoscope {

namespace huge_pages {
inline constexpr std::size_t kPage = 2u << 20;
// `bytes` of memory, in huge pages where it is at least one (then
// released with release(), given the same size); null only for 0 bytes.
void* take(std::size_t bytes);
void release(void* p, std::size_t bytes) noexcept;
}  // namespace huge_pages

// A std::allocator that asks for huge pages when a block is at least one.
template <class T>
struct HugePageAllocator {
  using value_type = T;
  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) {
    if (n > static_cast<std::size_t>(-1) / sizeof(T)) throw std::bad_array_new_length();
    return static_cast<T*>(huge_pages::take(n * sizeof(T)));
  }
  void deallocate(T* p, std::size_t n) noexcept { huge_pages::release(p, n * sizeof(T)); }
  template <class U>
  bool operator==(const HugePageAllocator<U>&) const noexcept {
    return true;
  }
};

}  // namespace servoscope
