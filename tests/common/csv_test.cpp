// CSV reading (src/common/csv.hpp): lines and fields as written, blank lines skipped, line
// numbers kept for messages, numbers only when the whole field is one.
#include "csv.hpp"

#include <cmath>

#include <gtest/gtest.h>

using namespace gaitevo;

TEST(Csv, HeaderRowsAndLineNumbers) {
  const CsvTable t = parse_csv("generation,best_fitness\r\n\n1, 0.5\n  \n2,0.75\n");
  ASSERT_TRUE(t.header);
  EXPECT_EQ(t.header->fields, (std::vector<std::string>{"generation", "best_fitness"}));
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0].line, 3);
  EXPECT_EQ(t.rows[0].fields, (std::vector<std::string>{"1", "0.5"}));  // trimmed
  EXPECT_EQ(t.rows[0].text, "1, 0.5");                                   // as written
  EXPECT_EQ(t.rows[1].line, 5);
  EXPECT_EQ(t.column("best_fitness"), 1);
  EXPECT_EQ(t.column("nothing"), -1);
}

TEST(Csv, EmptyFieldsAreKept) {
  const CsvTable t = parse_csv("a,b,c\n1,,\n");
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_EQ(t.rows[0].fields, (std::vector<std::string>{"1", "", ""}));
}

TEST(Csv, BlankTextHasNoHeader) {
  EXPECT_FALSE(parse_csv("").header);
  EXPECT_FALSE(parse_csv("\n \r\n").header);
  EXPECT_EQ(parse_csv("").column("a"), -1);
}

TEST(Csv, NumbersOnlyWhenTheWholeFieldIsOne) {
  EXPECT_EQ(parse_number("0.90000000000000002"), 0.9);
  EXPECT_EQ(parse_number("-2e-3"), -0.002);
  EXPECT_TRUE(std::isinf(*parse_number("inf")));
  EXPECT_TRUE(std::isnan(*parse_number("nan")));
  EXPECT_FALSE(parse_number(""));
  EXPECT_FALSE(parse_number("oops"));
  EXPECT_FALSE(parse_number("1.5x"));
  EXPECT_FALSE(parse_number("1e400"));
}
