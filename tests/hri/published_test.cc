#include "mjls/hri/published.h"

#include <stdexcept>

#include <gtest/gtest.h>

namespace mjls::hri {
namespace {

TEST(Published, HalfUnitOfTheLastPrintedDigit) {
  EXPECT_DOUBLE_EQ(HalfUnitOfLastDigit("-5.60"), 0.005);
  EXPECT_DOUBLE_EQ(HalfUnitOfLastDigit("239.8"), 0.05);
  EXPECT_DOUBLE_EQ(HalfUnitOfLastDigit("147.0"), 0.05);
  EXPECT_DOUBLE_EQ(HalfUnitOfLastDigit("12"), 0.5);
  EXPECT_DOUBLE_EQ(HalfUnitOfLastDigit("1.5e3"), 50.0);
  EXPECT_THROW(HalfUnitOfLastDigit("abc"), std::invalid_argument);
  EXPECT_THROW(HalfUnitOfLastDigit("1.2x"), std::invalid_argument);
  EXPECT_THROW(HalfUnitOfLastDigit(""), std::invalid_argument);
}

TEST(Published, WithinRoundingIsTheHalfUnitInclusive) {
  const PublishedNumber k = ParsePublishedNumber("-5.60");
  EXPECT_TRUE(k.WithinRounding(-5.605));
  EXPECT_TRUE(k.WithinRounding(-5.595));
  EXPECT_FALSE(k.WithinRounding(-5.6051));
  EXPECT_FALSE(k.WithinRounding(-5.58));
}

}  // namespace
}  // namespace mjls::hri
