// Formats rows of text as an aligned plain-text table with a header line, for the CLI.
//
// Column widths follow the widest cell (counted in UTF-8 code points); right-aligned columns
// suit numbers. Rows with fewer cells than columns are padded with empty cells. Not
// thread-safe.
#ifndef MOTIONQ_CLIENT_TABLE_PRINTER_H_
#define MOTIONQ_CLIENT_TABLE_PRINTER_H_

#include <string>
#include <vector>

namespace motionq::client {

class TablePrinter {
 public:
  enum class Align { kLeft, kRight };
  struct Column {
    std::string header;
    Align align = Align::kLeft;
  };

  explicit TablePrinter(std::vector<Column> columns);

  void AddRow(std::vector<std::string> cells);

  // Header, then one line per row; columns separated by two spaces, no trailing spaces.
  std::string Render() const;

 private:
  std::vector<Column> columns_;
  std::vector<std::vector<std::string>> rows_;
};

}  // namespace motionq::client

#endif  // MOTIONQ_CLIENT_TABLE_PRINTER_H_
