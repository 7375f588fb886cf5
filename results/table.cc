#include "results/table.h"

#include <algorithm>
#include <cstdio>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "common/json_escape.h"

namespace stitchlab {

void Table::AddRow(std::vector<std::string> cells) {
  cells.resize(headers_.size());
  rows_.push_back(std::move(cells));
}

std::string Table::Text() const {
  std::vector<size_t> width(headers_.size());
  for (size_t c = 0; c < headers_.size(); ++c) {
    width[c] = headers_[c].size();
    for (const auto& row : rows_) width[c] = std::max(width[c], row[c].size());
  }
  auto line = [&](const std::vector<std::string>& cells) {
    std::string out;
    for (size_t c = 0; c < cells.size(); ++c) {
      out += cells[c];
      if (c + 1 < cells.size()) out += std::string(width[c] - cells[c].size() + 2, ' ');
    }
    while (!out.empty() && out.back() == ' ') out.pop_back();
    return out + "\n";
  };
  std::string out = line(headers_);
  for (const auto& row : rows_) out += line(row);
  return out;
}

std::string Table::Csv() const {
  auto field = [](const std::string& text) {
    if (text.find_first_of(",\"\n") == std::string::npos) return text;
    std::string quoted = "\"";
    for (char ch : text) {
      if (ch == '"') quoted += '"';
      quoted += ch;
    }
    return quoted + "\"";
  };
  std::string out;
  auto line = [&](const std::vector<std::string>& cells) {
    for (size_t c = 0; c < cells.size(); ++c) out += (c ? "," : "") + field(cells[c]);
    out += "\n";
  };
  line(headers_);
  for (const auto& row : rows_) line(row);
  return out;
}

std::string Table::Json() const {
  std::string out = "[";
  for (size_t r = 0; r < rows_.size(); ++r) {
    out += r ? ",\n {" : "\n {";
    for (size_t c = 0; c < headers_.size(); ++c) {
      double number;
      const std::string& cell = rows_[r][c];
      const bool numeric = !cell.empty() && absl::SimpleAtod(cell, &number) &&
                           cell.find_first_not_of("0123456789.eE+-") == std::string::npos;
      absl::StrAppend(&out, c ? ", " : "", JsonQuote(headers_[c]), ": ",
                      numeric ? cell : JsonQuote(cell));
    }
    out += "}";
  }
  return out + (rows_.empty() ? "]\n" : "\n]\n");
}

std::string Table::Render(const std::string& format) const {
  if (format == "csv") return Csv();
  if (format == "json") return Json();
  return Text();
}

std::string FormatNumber(double value) {
  std::string text = absl::StrFormat("%.4f", value);
  while (text.find('.') != std::string::npos && (text.back() == '0' || text.back() == '.')) {
    const bool dot = text.back() == '.';
    text.pop_back();
    if (dot) break;
  }
  return text == "-0" ? "0" : text;
}

std::string JsonQuote(const std::string& text) {
  std::string out = "\"";
  AppendJsonEscaped(text, out);
  return out + "\"";
}

}  // namespace stitchlab
