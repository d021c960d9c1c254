#include "tvc/tuner/formats/csv_writer.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "tvc/tuner/base/fs_util.hpp"

namespace tvc::tuner {

std::string CsvCell(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
  return out;
}

CsvWriter::CsvWriter(std::vector<std::string> columns, std::vector<std::string> preamble)
    : columns_(std::move(columns)) {
  if (columns_.empty()) throw std::logic_error("CSV: no columns");
  for (const auto& line : preamble) {
    text_ += line;
    text_ += '\n';
  }
  for (std::size_t k = 0; k < columns_.size(); ++k) {
    if (k > 0) text_ += ',';
    text_ += CsvCell(columns_[k]);
  }
  text_ += '\n';
}

void CsvWriter::Separator() {
  if (cells_in_row_ >= columns_.size()) {
    throw std::logic_error("CSV: row " + std::to_string(rows_ + 1) + " has more than " +
                           std::to_string(columns_.size()) + " cells");
  }
  if (cells_in_row_ > 0) text_ += ',';
  ++cells_in_row_;
}

CsvWriter& CsvWriter::Cell(double value) {
  Separator();
  if (!std::isfinite(value)) {
    text_ += std::isnan(value) ? "nan" : (value > 0 ? "inf" : "-inf");
  } else if (decimals_ < 0) {
    text_ += FormatDouble(value);
  } else {
    char buf[512];
    std::snprintf(buf, sizeof buf, "%.*f", decimals_, value);
    text_ += buf;
  }
  return *this;
}

CsvWriter& CsvWriter::Cell(std::string_view text) {
  Separator();
  text_ += CsvCell(text);
  return *this;
}

void CsvWriter::EndRow() {
  if (cells_in_row_ != columns_.size()) {
    throw std::logic_error("CSV: row " + std::to_string(rows_ + 1) + " has " +
                           std::to_string(cells_in_row_) + " cells, expected " +
                           std::to_string(columns_.size()));
  }
  text_ += '\n';
  cells_in_row_ = 0;
  ++rows_;
}

void CsvWriter::AddRow(std::span<const double> values) {
  if (cells_in_row_ != 0) throw std::logic_error("CSV: AddRow inside an unfinished row");
  if (values.size() != columns_.size()) {
    throw std::logic_error("CSV: row " + std::to_string(rows_ + 1) + " has " +
                           std::to_string(values.size()) + " cells, expected " +
                           std::to_string(columns_.size()));
  }
  for (const double v : values) Cell(v);
  EndRow();
}

void CsvWriter::WriteAtomic(const std::filesystem::path& path) const {
  if (cells_in_row_ != 0) throw std::logic_error("CSV: write with an unfinished row");
  WriteFileAtomic(path, text_);
}

}  // namespace tvc::tuner
