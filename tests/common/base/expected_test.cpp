#include "common/base/expected.h"

#include <memory>
#include <string>

#include <gtest/gtest.h>

namespace cave {
namespace {

Expected<int> Half(int n) {
  if (n % 2 != 0) return Unexpected(std::to_string(n) + " is odd");
  return n / 2;
}

Status CheckPositive(int n) {
  if (n <= 0) return Unexpected("not positive");
  return OkStatus();
}

TEST(ExpectedTest, HoldsTheValueOrTheReason) {
  const Expected<int> ok = Half(8);
  ASSERT_TRUE(ok.has_value());
  EXPECT_TRUE(static_cast<bool>(ok));
  EXPECT_EQ(*ok, 4);
  EXPECT_EQ(ok.value(), 4);

  const Expected<int> failed = Half(7);
  ASSERT_FALSE(failed.has_value());
  EXPECT_FALSE(static_cast<bool>(failed));
  EXPECT_EQ(failed.error(), "7 is odd");
}

TEST(ExpectedTest, AStringValueIsNotMistakenForAReason) {
  // variant<string, string>: the index, not the type, tells success from failure.
  const Expected<std::string> value = std::string("text");
  const Expected<std::string> reason = Unexpected("why");
  ASSERT_TRUE(value.has_value());
  EXPECT_EQ(*value, "text");
  EXPECT_EQ(value->size(), 4u);
  ASSERT_FALSE(reason.has_value());
  EXPECT_EQ(reason.error(), "why");
}

TEST(ExpectedTest, MovesOutMoveOnlyValues) {
  Expected<std::unique_ptr<int>> made = std::make_unique<int>(3);
  ASSERT_TRUE(made);
  const std::unique_ptr<int> taken = *std::move(made);
  ASSERT_NE(taken, nullptr);
  EXPECT_EQ(*taken, 3);
}

TEST(ExpectedTest, StatusAndPrefix) {
  EXPECT_TRUE(CheckPositive(1).has_value());
  const Status failed = CheckPositive(0);
  ASSERT_FALSE(failed);
  EXPECT_EQ(failed.error(), "not positive");
  const Status outer = Prefixed("--threads", failed);
  ASSERT_FALSE(outer);
  EXPECT_EQ(outer.error(), "--threads: not positive");
  const Expected<int> outer_int = Prefixed("halving", Half(3));
  ASSERT_FALSE(outer_int);
  EXPECT_EQ(outer_int.error(), "halving: 3 is odd");
}

TEST(ExpectedTest, AssignStoresTheValueOrKeepsTheTarget) {
  int target = -1;
  ASSERT_TRUE(Assign(Half(10), &target));
  EXPECT_EQ(target, 5);
  const Status failed = Assign(Half(9), &target);
  ASSERT_FALSE(failed);
  EXPECT_EQ(failed.error(), "9 is odd");
  EXPECT_EQ(target, 5);
}

}  // namespace
}  // namespace cave
