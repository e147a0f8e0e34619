// Big allocations of the command-line tool on transparent huge pages (Linux with glibc).
//
// A conversion writes memory it has never touched (the subdivided mesh, then its file text:
// 100 MB for a level-2 mesh of 400k quads). On these virtual machines first touching memory
// costs about 2.4 ms a MB in 4 KB page faults, a tenth of that in 2 MB pages, so a conversion
// spent half its time in the kernel. Blocks of 4 MB and more are therefore aligned to 2 MB and
// marked MADV_HUGEPAGE (systems whose THP setting is "madvise" or "always" honour it; others
// ignore it); everything else is plain malloc. Only this executable replaces operator new: the
// editor's wasm heap and the tests keep the standard allocator.
#include <cstdlib>  // first: it defines __GLIBC__
#include <new>

#if defined(__linux__) && defined(__GLIBC__)
#include <sys/mman.h>

namespace {
constexpr std::size_t kHugePage = std::size_t(2) << 20;
constexpr std::size_t kHugeFrom = std::size_t(4) << 20;

void* allocate(std::size_t n) {
  if (n >= kHugeFrom) {
    const std::size_t rounded = (n + kHugePage - 1) & ~(kHugePage - 1);
    if (void* p = std::aligned_alloc(kHugePage, rounded)) {
      madvise(p, rounded, MADV_HUGEPAGE);  // advice only: a refusal changes nothing
      return p;
    }
  }
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
}  // namespace

void* operator new(std::size_t n) { return allocate(n); }
void* operator new[](std::size_t n) { return allocate(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return allocate(n);
  } catch (const std::bad_alloc&) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#endif
