// Memory of one block triangulation: a bump arena of large, huge-page-advised chunks
// that is reset (not freed) between the blocks of one worker.
//
// Why: CGAL's Compact_container grows in thousands of small blocks, each freshly faulted
// in page by page; in this VM a page fault costs microseconds, and faults were ~13 % of
// the tessellation time (perf, 1e5 spheres). Chunks of 32 MB advised as transparent
// huge pages fault 512x less often, take fewer TLB misses in the star walks, and are
// reused by the worker's next block instead of being returned to the system.
//
// Use: tessellation.cpp defines CGAL_ALLOCATOR(T) as ArenaAllocator<T> before including
// CGAL, and a worker installs an arena with ArenaScope for the lifetime of its blocks.
// Without an installed arena, and for requests below kMinArenaBytes (small handles
// CGAL may keep beyond a block), the allocator is std::allocator.
#pragma once
#include <sys/mman.h>

#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>
#include <vector>

namespace pack::voronoi::detail {

class BlockArena {
 public:
  static constexpr std::size_t kChunkBytes = std::size_t(32) << 20;
  static constexpr std::size_t kAlign = std::size_t(2) << 20;  // huge-page size

  BlockArena() = default;
  BlockArena(const BlockArena&) = delete;
  BlockArena& operator=(const BlockArena&) = delete;
  ~BlockArena() {
    for (const Chunk& c : chunks_) std::free(c.base);
  }

  void* allocate(std::size_t bytes) {
    bytes = (bytes + 63) & ~std::size_t(63);
    while (current_ < chunks_.size()) {
      Chunk& c = chunks_[current_];
      if (c.size - c.used >= bytes) {
        void* p = c.base + c.used;
        c.used += bytes;
        return p;
      }
      ++current_;
    }
    const std::size_t size = bytes > kChunkBytes ? (bytes + kAlign - 1) / kAlign * kAlign : kChunkBytes;
    char* base = static_cast<char*>(std::aligned_alloc(kAlign, size));
    if (!base) throw std::bad_alloc();
    madvise(base, size, MADV_HUGEPAGE);  // advice only: failure is harmless
    chunks_.push_back({base, size, bytes});
    current_ = chunks_.size() - 1;
    return base;
  }
  bool owns(const void* p) const {
    const char* q = static_cast<const char*>(p);
    for (const Chunk& c : chunks_)
      if (q >= c.base && q < c.base + c.size) return true;
    return false;
  }
  /// Everything allocated so far is released at once; the chunks stay for reuse.
  void reset() {
    for (Chunk& c : chunks_) c.used = 0;
    current_ = 0;
  }

 private:
  struct Chunk {
    char* base;
    std::size_t size, used;
  };
  std::vector<Chunk> chunks_;
  std::size_t current_ = 0;
};

inline thread_local BlockArena* tl_block_arena = nullptr;

/// Installs `arena` for this thread while in scope.
class ArenaScope {
 public:
  explicit ArenaScope(BlockArena& a) : previous_(tl_block_arena) { tl_block_arena = &a; }
  ~ArenaScope() { tl_block_arena = previous_; }
  ArenaScope(const ArenaScope&) = delete;
  ArenaScope& operator=(const ArenaScope&) = delete;

 private:
  BlockArena* previous_;
};

inline constexpr std::size_t kMinArenaBytes = 1024;

template <class T>
struct ArenaAllocator {
  using value_type = T;
  ArenaAllocator() noexcept = default;
  template <class U>
  ArenaAllocator(const ArenaAllocator<U>&) noexcept {}
  template <class U>
  struct rebind {
    using other = ArenaAllocator<U>;
  };

  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (tl_block_arena && bytes >= kMinArenaBytes)
      return static_cast<T*>(tl_block_arena->allocate(bytes));
    return std::allocator<T>().allocate(n);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    // Arena memory is released by reset(); everything else was std::allocator's.
    if (tl_block_arena && n * sizeof(T) >= kMinArenaBytes && tl_block_arena->owns(p)) return;
    std::allocator<T>().deallocate(p, n);
  }
  template <class U>
  bool operator==(const ArenaAllocator<U>&) const noexcept {
    return true;
  }
  template <class U>
  bool operator!=(const ArenaAllocator<U>&) const noexcept {
    return false;
  }
};

}  // namespace pack::voronoi::detail
