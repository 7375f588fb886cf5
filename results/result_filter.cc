#include "results/result_filter.h"

#include <algorithm>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_replace.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "proto/names.h"
#include "results/table.h"

namespace stitchlab {
namespace {

int Compare(const std::string& a, const std::string& b) {
  double x, y;
  if (absl::SimpleAtod(a, &x) && absl::SimpleAtod(b, &y)) return x < y ? -1 : (x > y ? 1 : 0);
  return a.compare(b) < 0 ? -1 : (a == b ? 0 : 1);
}

}  // namespace

std::optional<std::string> Lookup(const v1::ResultRow& row, const std::string& key) {
  if (auto it = row.params().find(key); it != row.params().end()) return it->second;
  if (auto it = row.values().find(key); it != row.values().end()) return FormatNumber(it->second);
  if (key == "stage") return row.stage();
  if (key == "state") return StateName(row.state());
  if (key == "trial") return absl::StrCat(row.trial_index());
  if (key == "job") return row.job_id();
  return std::nullopt;
}

absl::StatusOr<ResultFilter> ResultFilter::Parse(const std::string& expression) {
  ResultFilter filter;
  const std::string normalised = absl::StrReplaceAll(expression, {{" and ", ","}});
  for (absl::string_view part : absl::StrSplit(normalised, ',', absl::SkipWhitespace())) {
    const std::string clause(absl::StripAsciiWhitespace(part));
    size_t at = std::string::npos;
    std::string op;
    for (const char* candidate : {"==", "!=", "<=", ">=", "<", ">"}) {
      const size_t found = clause.find(candidate);
      if (found != std::string::npos && found < at) {
        at = found;
        op = candidate;
      }
    }
    if (at == std::string::npos || at == 0) {
      return absl::InvalidArgumentError(
          absl::StrCat("--filter: '", clause, "' is not KEY OP VALUE (OP one of == != < <= > >=)"));
    }
    Clause c;
    c.key = std::string(absl::StripAsciiWhitespace(clause.substr(0, at)));
    c.op = op;
    c.value = std::string(absl::StripAsciiWhitespace(clause.substr(at + op.size())));
    if (c.value.empty())
      return absl::InvalidArgumentError("--filter: '" + clause + "' lacks a value");
    filter.clauses_.push_back(std::move(c));
  }
  return filter;
}

bool ResultFilter::Matches(const v1::ResultRow& row) const {
  for (const Clause& c : clauses_) {
    std::optional<std::string> value = Lookup(row, c.key);
    if (!value) return false;
    const int cmp = Compare(*value, c.value);
    const bool ok = (c.op == "==" && cmp == 0) || (c.op == "!=" && cmp != 0) ||
                    (c.op == "<" && cmp < 0) || (c.op == "<=" && cmp <= 0) ||
                    (c.op == ">" && cmp > 0) || (c.op == ">=" && cmp >= 0);
    if (!ok) return false;
  }
  return true;
}

void OrderRows(std::vector<v1::ResultRow>& rows, const std::string& key) {
  if (key.empty()) return;
  const bool descending = key[0] == '-';
  const std::string name = descending ? key.substr(1) : key;
  std::stable_sort(rows.begin(), rows.end(), [&](const v1::ResultRow& a, const v1::ResultRow& b) {
    std::optional<std::string> x = Lookup(a, name), y = Lookup(b, name);
    if (!x || !y) return x.has_value() && !y.has_value();
    const int cmp = Compare(*x, *y);
    return descending ? cmp > 0 : cmp < 0;
  });
}

}  // namespace stitchlab
