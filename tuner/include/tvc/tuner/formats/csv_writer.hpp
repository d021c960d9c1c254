// A CSV writer for the tuner's tables (truth trajectories, Monte Carlo results, tuning history).
//
// One header row of column names, then rows of cells. Numbers are written with the shortest text
// that reads back as the same double (or with a fixed number of decimals when asked), NaN as
// "nan"; text cells are quoted only when they hold a comma, quote or line break (RFC 4180). Rows
// must have as many cells as there are columns: a mismatch is a programming error and throws
// std::logic_error naming the row.
#pragma once

#include <filesystem>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace tvc::tuner {

class CsvWriter {
 public:
  // `preamble` lines (without newline) are written before the header row, verbatim.
  explicit CsvWriter(std::vector<std::string> columns, std::vector<std::string> preamble = {});

  // decimals < 0: shortest round-trip text (the default); otherwise fixed with that many decimals.
  void set_decimals(int decimals) { decimals_ = decimals; }

  void AddRow(std::span<const double> values);
  void AddRow(std::initializer_list<double> values) {
    AddRow(std::span<const double>(values.begin(), values.size()));
  }
  // Cell by cell, for rows mixing text and numbers: Cell(...)..., then EndRow().
  CsvWriter& Cell(double value);
  CsvWriter& Cell(std::string_view text);
  void EndRow();

  std::size_t rows() const { return rows_; }
  std::size_t columns() const { return columns_.size(); }
  const std::string& str() const { return text_; }
  // The text written so far, leaving the writer empty to go on with the next rows: a long table
  // leaves in pieces as it grows (the pieces joined are str() of the whole table).
  std::string Take() { return std::exchange(text_, std::string()); }
  void WriteAtomic(const std::filesystem::path& path) const;

 private:
  void Separator();
  std::vector<std::string> columns_;
  std::string text_;
  std::size_t rows_ = 0;
  std::size_t cells_in_row_ = 0;
  int decimals_ = -1;
};

// `text` as one CSV cell: quoted (quotes doubled) when it holds a comma, quote or line break.
std::string CsvCell(std::string_view text);

}  // namespace tvc::tuner
