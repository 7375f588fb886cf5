#pragma once

#include <string>
#include <vector>

namespace stitchlab {

// A listing printed as an aligned text table, CSV or JSON (an array of objects keyed by the
// headers; cells that parse as numbers are written as numbers).
class Table {
 public:
  explicit Table(std::vector<std::string> headers) : headers_(std::move(headers)) {}

  void AddRow(std::vector<std::string> cells);
  size_t rows() const { return rows_.size(); }

  std::string Text() const;
  std::string Csv() const;
  std::string Json() const;
  // "table" | "csv" | "json"; anything else is the caller's error to report beforehand.
  std::string Render(const std::string& format) const;

 private:
  std::vector<std::string> headers_;
  std::vector<std::vector<std::string>> rows_;
};

// Formats a number the way tables show it: up to 4 significant decimals, no trailing zeros.
std::string FormatNumber(double value);
std::string JsonQuote(const std::string& text);

}  // namespace stitchlab
