// BoundedVector: a vector of at most Capacity elements stored inline.
#include "ncsmac/core/bounded_vector.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <compare>
#include <cstdint>
#include <limits>
#include <list>
#include <stdexcept>
#include <type_traits>
#include <vector>

namespace ncsmac {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

using Small = BoundedVector<double, 4>;

TEST(BoundedVector, StartsEmptyAndHoldsWhatWasPushedInOrder) {
  Small v;
  EXPECT_TRUE(v.empty());
  EXPECT_EQ(v.size(), 0u);
  EXPECT_EQ(v.begin(), v.end());
  v.push_back(1.5);
  v.push_back(-2.0);
  EXPECT_FALSE(v.empty());
  EXPECT_THAT(v, ElementsAre(1.5, -2.0));
  EXPECT_EQ(v.front(), 1.5);
  EXPECT_EQ(v.back(), -2.0);
  EXPECT_EQ(v[1], -2.0);
  EXPECT_EQ(v.at(0), 1.5);
  v.pop_back();
  EXPECT_THAT(v, ElementsAre(1.5));
  v.clear();
  EXPECT_TRUE(v.empty());
  EXPECT_EQ(Small::capacity(), 4u);
  EXPECT_EQ(Small::max_size(), 4u);
}

TEST(BoundedVector, ConstructsFromAListACountOrARange) {
  EXPECT_THAT((Small{1.0, 2.0, 3.0}), ElementsAre(1.0, 2.0, 3.0));
  EXPECT_THAT(Small(3), ElementsAre(0.0, 0.0, 0.0));
  EXPECT_THAT(Small(2, 7.0), ElementsAre(7.0, 7.0));
  const std::vector<double> source{4.0, 5.0};
  EXPECT_THAT(Small(source.begin(), source.end()), ElementsAre(4.0, 5.0));
  const std::list<double> linked{6.0, 7.0, 8.0};  // an input range without random access
  EXPECT_THAT(Small(linked.begin(), linked.end()), ElementsAre(6.0, 7.0, 8.0));
}

TEST(BoundedVector, ThrowsLengthErrorPastItsCapacityNamingIt) {
  Small full{1.0, 2.0, 3.0, 4.0};
  try {
    full.push_back(5.0);
    FAIL() << "push_back past the capacity did not throw";
  } catch (const std::length_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("5 elements, more than its capacity of 4"));
  }
  EXPECT_THAT(full, ElementsAre(1.0, 2.0, 3.0, 4.0));  // unchanged
  EXPECT_THROW(full.resize(5), std::length_error);
  EXPECT_EQ(full.size(), 4u);
  EXPECT_THROW(full.assign(5, 0.0), std::length_error);
  EXPECT_THROW((Small{1.0, 2.0, 3.0, 4.0, 5.0}), std::length_error);
  EXPECT_THROW(Small(5), std::length_error);
  const std::vector<double> five(5, 1.0);
  EXPECT_THROW(Small(five.begin(), five.end()), std::length_error);
  const std::list<double> linked(5, 1.0);
  EXPECT_THROW(Small(linked.begin(), linked.end()), std::length_error);
  Small v{1.0};
  EXPECT_THROW(v.assign(five.begin(), five.end()), std::length_error);
  EXPECT_TRUE(v.empty());  // as documented: a failed assign leaves it empty
}

TEST(BoundedVector, AtThrowsOutOfRangePastTheSizeNotTheCapacity) {
  Small v{1.0, 2.0};
  EXPECT_THROW(v.at(2), std::out_of_range);
  EXPECT_THROW(static_cast<const Small&>(v).at(3), std::out_of_range);
  v.at(1) = 9.0;
  EXPECT_EQ(v[1], 9.0);
}

TEST(BoundedVector, ResizeKeepsTheFirstElementsAndValueInitialisesNewOnes) {
  Small v{1.0, 2.0, 3.0};
  v.resize(1);
  EXPECT_THAT(v, ElementsAre(1.0));
  v.resize(3);  // the 2.0 and 3.0 written before are gone
  EXPECT_THAT(v, ElementsAre(1.0, 0.0, 0.0));
  v.resize(4, 8.0);
  EXPECT_THAT(v, ElementsAre(1.0, 0.0, 0.0, 8.0));
  v.assign(2, 6.0);
  EXPECT_THAT(v, ElementsAre(6.0, 6.0));
  v = {3.0};
  EXPECT_THAT(v, ElementsAre(3.0));
}

TEST(BoundedVector, CopiesAreIndependentAndOfEverySize) {
  for (std::size_t size = 0; size <= Small::capacity(); ++size) {
    Small original;
    for (std::size_t k = 0; k < size; ++k) original.push_back(static_cast<double>(k) + 0.5);
    Small copy(original);
    EXPECT_EQ(copy, original) << size << " elements";
    Small assigned{9.0, 9.0, 9.0};
    assigned = original;
    EXPECT_EQ(assigned, original) << size << " elements";
    if (size > 0) {
      copy[0] = -1.0;
      EXPECT_EQ(original[0], 0.5);  // the copy has storage of its own
    }
  }
  Small self{1.0, 2.0};
  const Small& same = self;
  self = same;
  EXPECT_THAT(self, ElementsAre(1.0, 2.0));
}

TEST(BoundedVector, StoresItsElementsInline) {
  Small v{1.0, 2.0};
  const auto* object = reinterpret_cast<const unsigned char*>(&v);
  const auto* first = reinterpret_cast<const unsigned char*>(v.data());
  EXPECT_GE(first, object);
  EXPECT_LE(first + sizeof(double) * Small::capacity(), object + sizeof(Small));
  // The count takes the narrowest unsigned type that holds the capacity.
  EXPECT_EQ(sizeof(BoundedVector<std::uint16_t, 1024>), 2 + 2 * 1024u);
  EXPECT_EQ(sizeof(BoundedVector<std::uint8_t, 255>), 1 + 255u);
  static_assert(std::is_trivially_destructible_v<Small>);
}

TEST(BoundedVector, ComparesTheElementsInUseLexicographically) {
  Small a{1.0, 2.0};
  Small b{1.0, 2.0, 3.0};
  b.pop_back();  // the 3.0 left in b's array takes no part
  EXPECT_EQ(a, b);
  b.push_back(0.0);
  EXPECT_NE(a, b);
  EXPECT_LT(a, b);  // a prefix is less
  EXPECT_GT((Small{1.0, 3.0}), b);
  EXPECT_EQ(a <=> b, std::partial_ordering::less);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE((Small{nan}), (Small{nan}));  // values, not bits, as std::vector's
  EXPECT_EQ((Small{nan} <=> Small{nan}), std::partial_ordering::unordered);
  using Ids = BoundedVector<std::uint16_t, 8>;
  EXPECT_EQ((Ids{1, 2} <=> Ids{1, 3}), std::strong_ordering::less);
}

}  // namespace
}  // namespace ncsmac
