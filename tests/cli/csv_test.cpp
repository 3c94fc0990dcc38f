#include "cli/csv.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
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
  std::size_t at = 0;
  EXPECT_FALSE(split_csv_line(R"(1,"2,3)", &f, &err, &at));
  EXPECT_NE(err.find("unterminated quoted field (the quote at column 3"), std::string::npos);
  EXPECT_EQ(at, 6u);
}

TEST(CsvSplit, AQuoteInsideAnUnquotedFieldIsNamedAsSuchAtItsPlace) {
  std::vector<std::string_view> f;
  std::string err;
  std::size_t at = 0;
  EXPECT_FALSE(split_csv_line(R"(ab"c,1,2)", &f, &err, &at));
  EXPECT_NE(err.find("a quote inside an unquoted field"), std::string::npos) << err;
  EXPECT_EQ(at, 2u);
  EXPECT_FALSE(split_csv_line(R"(1,"ab"c,2)", &f, &err, &at));
  EXPECT_NE(err.find("text after the closing quote"), std::string::npos) << err;
  EXPECT_EQ(at, 6u);
}

TEST(CsvSplit, BlanksAroundAQuotedFieldAndLineEndsInsideItAreAccepted) {
  std::vector<std::string_view> f;
  std::string err;
  ASSERT_TRUE(split_csv_line("a, \"b,c\" ,\"x\ny\"", &f, &err)) << err;
  ASSERT_EQ(f.size(), 3u);
  EXPECT_EQ(unquote(f[1]), "b,c");
  EXPECT_EQ(unquote(f[2]), "x\ny");
}

TEST(CsvRecord, AQuotedFieldSpansLinesOnlyWhenALaterLineClosesItAsAFieldEnds) {
  constexpr std::size_t kMax = 1000;
  EXPECT_EQ(csv_record_size("a,b\nc\n", true, kMax), 4u);
  EXPECT_EQ(csv_record_size("\"multi\nline\",1\nnext\n", true, kMax), 15u);
  EXPECT_EQ(csv_record_size("\"a\nb\nc\",1\n", true, kMax), 10u);
  // A stray opening quote costs its own line only: no later line closes it as a field ends.
  EXPECT_EQ(csv_record_size("\"abc,1\nx,1\nab\"c,1\n", true, kMax), 7u);
  EXPECT_EQ(csv_record_size("\"abc,1\nx,1\n", true, kMax), 7u);
  // ... nor beyond max_bytes.
  EXPECT_EQ(csv_record_size("\"abc,1\nxxxxxxxx\",1\n", true, 8), 7u);
  // More text is needed to decide.
  EXPECT_EQ(csv_record_size("\"abc,1\nx,1\n", false, kMax), std::string_view::npos);
  EXPECT_EQ(csv_record_size("a,b", true, kMax), std::string_view::npos);
}

// A field in a message: control characters escaped (a carriage return echoed raw moved the
// cursor back over the message), UTF-8 kept, a long field cut without splitting a character.
TEST(CsvExcerpt, ControlCharactersAreEscapedAndLongFieldsCut) {
  EXPECT_EQ(field_excerpt("1\r"), "1\\r");
  EXPECT_EQ(field_excerpt(std::string("a\tb\nc\x01\x7f", 7)), "a\\tb\\nc\\x01\\x7f");
  EXPECT_EQ(field_excerpt(std::string("x\0y", 3)), "x\\x00y");
  EXPECT_EQ(field_excerpt("d\xc3\xa9g"), "d\xc3\xa9g");
  const std::string wide(47, 'a');
  EXPECT_EQ(field_excerpt(wide + "\xc3\xa9" + std::string(40, 'b')), wide + "... (89 bytes)");
  EXPECT_EQ(field_excerpt(std::string(47, 'a') + "\r" + std::string(40, 'b')),
            wide + "\\r... (88 bytes)");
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
  for (const char* text : {"+-5", "-+5", "++5", "+", "-", "+ 5", "0x10"}) {
    NumberProblem problem = NumberProblem::kNone;
    EXPECT_FALSE(parse_number(text, &problem)) << text;
    EXPECT_EQ(problem, NumberProblem::kNotANumber) << text;
  }
  EXPECT_TRUE(std::isnan(parse_number("nan").value()));
  EXPECT_TRUE(std::isinf(parse_number("inf").value()));
}

TEST(CsvNumber, ADecimalBelowTheSmallestSubnormalIsZeroAndOneAboveTheLargestDoubleIsRefused) {
  NumberProblem problem = NumberProblem::kNone;
  for (const char* tiny : {"1e-400", "2e-324", "0.000001e-320", "123456e-340", "1e-99999999999"}) {
    const auto v = parse_number(tiny, &problem);
    ASSERT_TRUE(v) << tiny;
    EXPECT_EQ(*v, 0.0) << tiny;
    EXPECT_FALSE(std::signbit(*v)) << tiny;
    EXPECT_EQ(problem, NumberProblem::kNone);
  }
  EXPECT_TRUE(std::signbit(parse_number("-1e-400").value()));
  EXPECT_EQ(parse_number("+4e-324").value(), std::numeric_limits<double>::denorm_min());
  for (const char* huge : {"1e400", "-1e400", "+1.8e308", "1000e306", "0.01e311"}) {
    EXPECT_FALSE(parse_number(huge, &problem)) << huge;
    EXPECT_EQ(problem, NumberProblem::kOutOfRange) << huge;
  }
  EXPECT_FALSE(parse_number("  ", &problem));
  EXPECT_EQ(problem, NumberProblem::kEmpty);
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
