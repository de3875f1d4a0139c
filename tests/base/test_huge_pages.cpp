// The allocator for the few big buffers a read fills at once
// (base/huge_pages.hpp): blocks of a huge page or more are aligned to one,
// so that the kernel can map each 2 MiB at a fault; smaller ones are
// ordinary. Under ASan a block given back the wrong way (free for new, or
// the reverse) fails here.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "servoscope/base/huge_pages.hpp"

namespace servoscope {
namespace {

struct Sample {
  std::int64_t t;
  float v;
  std::uint32_t line;
};

TEST(HugePages, BigBlocksAreAlignedToAHugePageAndHoldWhatIsWritten) {
  std::vector<Sample, HugePageAllocator<Sample>> big;
  big.reserve(1u << 18);  // 4 MiB: the analog levels' first window
  ASSERT_EQ(reinterpret_cast<std::uintptr_t>(big.data()) % huge_pages::kPage, 0u);
  for (std::uint32_t i = 0; i < (1u << 18); ++i) big.push_back({i * 1000, static_cast<float>(i % 7), i});
  std::uint64_t sum = 0;
  for (const Sample& s : big) sum += s.line + static_cast<std::uint64_t>(s.v);
  EXPECT_EQ(sum, (std::uint64_t{1} << 18) * ((1u << 18) - 1) / 2 + 786429);  // Σ i, and Σ (i mod 7) over 2^18
  big.clear();
  big.shrink_to_fit();  // given back as taken (ASan: no mismatch)
  EXPECT_EQ(big.capacity(), 0u);
}

TEST(HugePages, SmallBlocksAreOrdinaryAndGrowByTheVectorsRules) {
  std::vector<int, HugePageAllocator<int>> v;
  for (int i = 0; i < 1000; ++i) v.push_back(i);  // a few reallocations below a huge page
  EXPECT_EQ(v.size(), 1000u);
  EXPECT_EQ(v[999], 999);
  std::vector<int, HugePageAllocator<int>> copy = v;
  EXPECT_EQ(copy, v);
  EXPECT_THROW(HugePageAllocator<Sample>().allocate(static_cast<std::size_t>(-1) / 4), std::bad_array_new_length);
}

}  // namespace
}  // namespace servoscope
