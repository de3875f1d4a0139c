#include "servoscope/base/huge_pages.hpp"

#include <sys/mman.h>

#include <cstdlib>

namespace servoscope::huge_pages {

void* take(std::size_t bytes) {
  if (bytes < kPage) return ::operator new(bytes);
  // whole huge pages, aligned to one, so that each can be one mapping
  const std::size_t size = (bytes + kPage - 1) / kPage * kPage;
  void* p = std::aligned_alloc(kPage, size);
  if (!p) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
  ::madvise(p, size, MADV_HUGEPAGE);  // advice: refused or unsupported, the pages are ordinary
#endif
  return p;
}

void release(void* p, std::size_t bytes) noexcept {
  if (bytes < kPage) {
    ::operator delete(p);
    return;
  }
  std::free(p);
}

}  // namespace servoscope::huge_pages
