#include "client/table_printer.h"

#include <gtest/gtest.h>

namespace motionq::client {
namespace {

TEST(TablePrinterTest, AlignsColumnsToTheWidestCell) {
  TablePrinter table(
      {{"rank", TablePrinter::Align::kRight}, {"name"}, {"distance", TablePrinter::Align::kRight}});
  table.AddRow({"1", "07_01.amc", "0.000000"});
  table.AddRow({"10", "a", "12.5"});
  EXPECT_EQ(table.Render(),
            "rank  name       distance\n"
            "   1  07_01.amc  0.000000\n"
            "  10  a              12.5\n");
}

TEST(TablePrinterTest, CountsUtf8CodePointsAndTrimsTrailingSpaces) {
  TablePrinter table({{"name"}, {"label"}});
  table.AddRow({"\xC3\xBC\xC3\xBC", ""});
  table.AddRow({"abc"});
  EXPECT_EQ(table.Render(),
            "name  label\n"
            "\xC3\xBC\xC3\xBC\n"
            "abc\n");
}

TEST(TablePrinterTest, HeaderOnlyWhenEmpty) {
  TablePrinter table({{"id", TablePrinter::Align::kRight}, {"name"}});
  EXPECT_EQ(table.Render(), "id  name\n");
}

}  // namespace
}  // namespace motionq::client
