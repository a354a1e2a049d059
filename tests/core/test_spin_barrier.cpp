// SpinBarrier: every thread sees every other thread's writes of the same round, for more
// threads than cores (the yield path) and for a team smaller than the barrier's room.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

#include "core/spin_barrier.h"

namespace pack {
namespace {

// Each round every thread writes its slot (a plain write), waits, reads every slot and
// counts those not of this round, then waits again before the next round overwrites them.
int stale_reads(SpinBarrier& barrier, int team, int rounds) {
  std::vector<int> value(static_cast<std::size_t>(team), -1);
  std::atomic<int> stale{0};
  std::vector<std::thread> threads;
  for (int rank = 0; rank < team; ++rank)
    threads.emplace_back([&, rank] {
      int mine = 0;
      for (int k = 0; k < rounds; ++k) {
        value[static_cast<std::size_t>(rank)] = k;
        barrier.wait(rank, team);
        for (int u = 0; u < team; ++u) mine += value[static_cast<std::size_t>(u)] != k;
        barrier.wait(rank, team);
      }
      stale += mine;
    });
  for (auto& t : threads) t.join();
  return stale.load();
}

TEST(SpinBarrier, EveryThreadSeesTheRoundsWritesOfAllOthers) {
  SpinBarrier b;
  b.reset(2);
  EXPECT_EQ(stale_reads(b, 2, 200000), 0);
}

TEST(SpinBarrier, MoreThreadsThanCoresStillMeetEachRound) {
  SpinBarrier b;
  b.reset(5);  // 5 threads on the 2 cores of CI: the waits must yield to progress
  EXPECT_EQ(stale_reads(b, 5, 2000), 0);
}

TEST(SpinBarrier, ATeamSmallerThanTheRoomAndATeamOfOne) {
  SpinBarrier b;
  b.reset(8);
  EXPECT_EQ(b.capacity(), 8);
  EXPECT_EQ(stale_reads(b, 3, 4000), 0);
  b.reset(8);
  b.wait(0, 1);  // alone: returns at once
  EXPECT_EQ(stale_reads(b, 1, 10), 0);
}

}  // namespace
}  // namespace pack
