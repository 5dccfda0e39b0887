#include "nav/core/csv_line.hpp"

#include <gtest/gtest.h>

namespace nav {

TEST(CsvLine, GivenQuotedCellsWhenSplitThenQuotesAndCommasInsideKept) {
  std::vector<std::string> cells;
  ASSERT_FALSE(splitCsvLine(R"(1,"a,b","say ""hi""",)", cells));
  ASSERT_EQ(cells.size(), 4u);
  EXPECT_EQ(cells[1], "a,b");
  EXPECT_EQ(cells[2], "say \"hi\"");
  EXPECT_EQ(cells[3], "");
}

TEST(CsvLine, GivenBrokenQuotingWhenSplitThenError) {
  std::vector<std::string> cells;
  EXPECT_TRUE(splitCsvLine(R"(1,"open)", cells));
  EXPECT_TRUE(splitCsvLine(R"(1,"a"b)", cells));
  EXPECT_TRUE(splitCsvLine(R"(1,a"b)", cells));
}

TEST(CsvLine, GivenNumbersWhenParsedThenOnlyFiniteDecimalsAccepted) {
  EXPECT_DOUBLE_EQ(*parseFiniteDouble(" -12.5e1 "), -125.0);
  EXPECT_DOUBLE_EQ(*parseFiniteDouble("+3"), 3.0);
  EXPECT_FALSE(parseFiniteDouble("nan"));
  EXPECT_FALSE(parseFiniteDouble("inf"));
  EXPECT_FALSE(parseFiniteDouble("-Infinity"));
  EXPECT_FALSE(parseFiniteDouble("1.2.3"));
  EXPECT_FALSE(parseFiniteDouble("12abc"));
  EXPECT_FALSE(parseFiniteDouble(""));
}

}  // namespace nav
