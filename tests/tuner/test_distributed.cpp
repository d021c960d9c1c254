// The on-demand dealing and the gather by index, in one process (the MPI paths run in the
// mpi_end_to_end test).
#include <gtest/gtest.h>

#include <utility>
#include <vector>

#include "tvc/tuner/base/distributed.hpp"

namespace tvc::tuner {
namespace {

TEST(WorkDealer, DealsEveryItemOnceInShrinkingChunksOfAtLeastTheMinimum) {
  WorkDealer dealer(1000, 3);
  std::vector<int> dealt(1000, 0);
  int previous = 1000;
  for (std::pair<int, int> c = dealer.Next(); c.first < c.second; c = dealer.Next()) {
    const int size = c.second - c.first;
    EXPECT_LE(size, previous);
    EXPECT_TRUE(size >= 3 || c.second == 1000) << size;
    previous = size;
    for (int k = c.first; k < c.second; ++k) ++dealt[static_cast<size_t>(k)];
  }
  dealer.Finish();
  for (int k = 0; k < 1000; ++k) EXPECT_EQ(dealt[static_cast<size_t>(k)], 1) << k;
  EXPECT_EQ(dealer.Next(), std::make_pair(1000, 1000));  // dealt: stays empty
}

TEST(GatherByIndex, PutsEachItemInItsSlotAndRefusesAGapOrATwin) {
  const std::vector<std::pair<int, double>> held{{2, 20.0}, {0, 0.5}, {1, 10.0}};
  EXPECT_EQ(GatherByIndex(held, 3), (std::vector<double>{0.5, 10.0, 20.0}));
  EXPECT_THROW(GatherByIndex(held, 4), std::logic_error);  // index 3 held by nobody
  const std::vector<std::pair<int, double>> twice{{0, 1.0}, {0, 2.0}};
  EXPECT_THROW(GatherByIndex(twice, 2), std::logic_error);
}

}  // namespace
}  // namespace tvc::tuner
