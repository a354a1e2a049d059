// A barrier for the threads of one OpenMP region that costs one cache-line transfer, not
// the several of a counter-based barrier: each thread publishes how many barriers it has
// reached in a line of its own and waits until every other thread's count has caught up.
// On a two-core machine whose cores are ~370 ns apart (a line's round trip) an empty
// `#pragma omp barrier` took 1.35 us and this one 0.2-0.27 us (measured 2026-12-25); the
// DEM crosses two per step (src/dem/README.md, "The engine's work").
#pragma once
#include <atomic>
#include <cstdint>
#include <memory>
#include <thread>

namespace pack {

class SpinBarrier {
 public:
  /// Room for `threads` threads, every count zero. Call outside the region that waits.
  void reset(int threads) {
    const int n = threads < 1 ? 1 : threads;
    if (n != capacity_) {
      capacity_ = n;
      slots_ = std::make_unique<Slot[]>(static_cast<std::size_t>(n));
    } else {
      for (int k = 0; k < n; ++k) slots_[static_cast<std::size_t>(k)].count.store(0, std::memory_order_relaxed);
    }
  }
  int capacity() const { return capacity_; }

  /// Returns once each of the `team` threads (ranks 0..team-1, team <= capacity()) has
  /// called wait as often as the caller has. Release/acquire: everything a thread wrote
  /// before its call is visible to every thread after theirs. Spins with a pause hint,
  /// then yields the core, so an oversubscribed machine still makes progress.
  void wait(int rank, int team) {
    if (team <= 1) return;
    Slot& mine = slots_[static_cast<std::size_t>(rank)];
    const std::uint64_t reached = mine.count.load(std::memory_order_relaxed) + 1;
    mine.count.store(reached, std::memory_order_release);
    for (int u = 0; u < team; ++u) {
      if (u == rank) continue;
      const std::atomic<std::uint64_t>& other = slots_[static_cast<std::size_t>(u)].count;
      for (unsigned spins = 0; other.load(std::memory_order_acquire) < reached; ++spins) {
        if (spins < kSpinsBeforeYield) pause();
        else std::this_thread::yield();
      }
    }
  }

 private:
  struct alignas(64) Slot {  // one cache line each: no thread writes another's line
    std::atomic<std::uint64_t> count{0};
  };
  // ~50-100 us of pauses: far above a step's imbalance, far below a scheduler slice.
  static constexpr unsigned kSpinsBeforeYield = 2048;
  static void pause() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#elif defined(__aarch64__)
    asm volatile("yield");
#endif
  }
  std::unique_ptr<Slot[]> slots_;
  int capacity_ = 0;
};

}  // namespace pack
