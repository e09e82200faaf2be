#include <gtest/gtest.h>

#include "core/rational.hpp"

using namespace bguard;

TEST(Rational, ParsesIntegersAndFractions) {
  EXPECT_EQ(*parse_rational_string("3/6"), Rational(1, 2));
  EXPECT_EQ(*parse_rational_string("-7"), Rational(-7));
  EXPECT_EQ(*parse_rational_string("+10/4"), Rational(5, 2));
  EXPECT_EQ(*parse_rational_string("123456789012345678901234567890/1"),
            Rational(mpz_class("123456789012345678901234567890")));
}

TEST(Rational, RejectsNonRationalText) {
  for (const char* bad : {"", "1.5", "1/0", "a/b", "1/", "/2", " 1", "nan", "inf", "1e3", "--1"})
    EXPECT_FALSE(parse_rational_string(bad).has_value()) << bad;
}

TEST(Rational, DoubleRoundTripIsExact) {
  for (double v : {0.1, -1e-300, 1e300, 1.0 / 3.0, 5e-324, 123456.789}) {
    const Rational q = rational_from_double(v);
    double back = 0;
    ASSERT_TRUE(exact_double(q, &back));
    EXPECT_EQ(back, v);
    EXPECT_EQ(std::strtod(double_to_string(v).c_str(), nullptr), v);
  }
  EXPECT_FALSE(exact_double(Rational(1, 3)));
  Rational half(-2, 4);
  half.canonicalize();
  EXPECT_EQ(rational_to_string(half), "-1/2");
}
