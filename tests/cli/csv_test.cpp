#include "cli/csv.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace setloc::cli {
namespace {

TEST(CsvSplit, SplitsAtUnquotedCommasOnly) {
  std::vector<std::string_view> f;
  std::string err;
  ASSERT_TRUE(split_csv_line(R"(a,"b,c",,"d""e")", &f, &err));
  ASSERT_EQ(f.size(), 4u);
  EXPECT_EQ(f[0], "a");
  EXPECT_EQ(f[1], R"("b,c")");
  EXPECT_EQ(f[2], "");
  EXPECT_EQ(unquote(f[3]), "d\"e");
}

TEST(CsvSplit, AnUnterminatedQuoteIsAnError) {
  std::vector<std::string_view> f;
  std::string err;
  EXPECT_FALSE(split_csv_line(R"(1,"2,3)", &f, &err));
  EXPECT_NE(err.find("unterminated"), std::string::npos);
}

TEST(CsvNumber, ParsesDecimalsWithBlanksAndRejectsTheRest) {
  EXPECT_EQ(parse_number(" 12.5 ").value(), 12.5);
  EXPECT_EQ(parse_number("+3").value(), 3.0);
  EXPECT_EQ(parse_number("-1e-3").value(), -1e-3);
  EXPECT_EQ(parse_number("\"7\"").value(), 7.0);
  EXPECT_FALSE(parse_number(""));
  EXPECT_FALSE(parse_number("   "));
  EXPECT_FALSE(parse_number("12abc"));
  EXPECT_FALSE(parse_number("abc"));
  EXPECT_FALSE(parse_number("1,5"));
  EXPECT_FALSE(parse_number("1e400"));  // out of range is not a silent infinity
  EXPECT_TRUE(std::isnan(parse_number("nan").value()));
  EXPECT_TRUE(std::isinf(parse_number("inf").value()));
}

TEST(CsvNumber, PrintedNumbersReadBackExactly) {
  std::mt19937_64 rng(5);
  for (int i = 0; i < 100000; ++i) {
    double v;
    do {
      v = std::bit_cast<double>(rng());
    } while (!std::isfinite(v));
    std::string s;
    append_number(&s, v);
    ASSERT_EQ(parse_number(s).value(), v) << s;
  }
}

}  // namespace
}  // namespace setloc::cli
