// CellStates: an occupancy grid's states as a vector of their own or as a view into
// someone else's bytes (a mapped .pmmap). Reading a view never copies it; the first write
// copies it and leaves the viewed bytes as they were; the release hook reaches the view.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <vector>

#include "pm/field/cell_states.hpp"
#include "pm/field/grid2d.hpp"

namespace pm::field {
namespace {

struct Viewed {
  std::shared_ptr<std::vector<std::uint8_t>> bytes =
      std::make_shared<std::vector<std::uint8_t>>(std::vector<std::uint8_t>{0, 1, 2, 1, 1, 0});
  std::shared_ptr<std::size_t> released = std::make_shared<std::size_t>(0);
  CellStates states() const {
    const auto count = released;
    return CellStates(CellBuffer<std::uint8_t>(bytes, bytes->data(), bytes->size(),
                                               [count](const void*, std::size_t n) { *count += n; }));
  }
};

TEST(CellStates, AViewReadsTheBytesWhereTheyAre) {
  const Viewed v;
  const CellStates s = v.states();
  ASSERT_TRUE(s.isView());
  EXPECT_EQ(s.data(), v.bytes->data());  // not a copy
  ASSERT_EQ(s.size(), 6u);
  EXPECT_EQ(s[2], 2);
  EXPECT_EQ(std::count(s.begin(), s.end(), std::uint8_t{1}), 3);
  const CellStates copy = s;  // a copy of a view is a view of the same bytes
  EXPECT_TRUE(copy.isView());
  EXPECT_EQ(copy.data(), v.bytes->data());
  EXPECT_EQ(copy, CellStates(*v.bytes));
}

TEST(CellStates, TheFirstWriteCopiesAndLeavesTheViewedBytesAlone) {
  const Viewed v;
  CellStates s = v.states();
  s[0] = kOccupied;
  EXPECT_FALSE(s.isView());
  EXPECT_NE(s.data(), v.bytes->data());
  EXPECT_EQ(s[0], kOccupied);
  EXPECT_EQ((*v.bytes)[0], 0);  // the file's bytes are untouched
  EXPECT_EQ(s[5], 0);
  EXPECT_NE(s, CellStates(*v.bytes));
}

TEST(CellStates, ReleaseReachesAViewAndLeavesOwnedStatesAlone) {
  const Viewed v;
  const CellStates s = v.states();
  s.releaseResident();
  EXPECT_EQ(*v.released, 6u);
  CellStates owned(4, kFree);
  owned.releaseResident();  // nothing to hand back
  EXPECT_EQ(owned.size(), 4u);
  EXPECT_EQ(owned[3], kFree);
  owned.assign(v.bytes->begin(), v.bytes->end());
  EXPECT_EQ(owned, v.states());
}

TEST(CellStates, AnOccupancyGridCountsThroughAView) {
  const Viewed v;
  OccupancyGrid2D g;
  g.geometry.width = 3;
  g.geometry.height = 2;
  g.state = v.states();
  EXPECT_EQ(g.count(kFree), 3u);
  EXPECT_TRUE(g.isOccupied(2, 0));
  EXPECT_TRUE(g.state.isView());  // const reads did not copy
}

}  // namespace
}  // namespace pm::field
