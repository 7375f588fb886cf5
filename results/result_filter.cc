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

std::vector<int> RowOrder(const std::vector<v1::ResultRow>& rows, const std::string& key) {
  std::vector<int> order(rows.size());
  for (size_t i = 0; i < rows.size(); ++i) order[i] = static_cast<int>(i);
  if (key.empty()) return order;
  const bool descending = key[0] == '-';
  const std::string name = descending ? key.substr(1) : key;
  // Each row's key looked up and parsed once: Compare's rule on precomputed values.
  struct SortKey {
    bool present = false, numeric = false;
    double number = 0;
    std::string text;
  };
  std::vector<SortKey> keys(rows.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    std::optional<std::string> text = Lookup(rows[i], name);
    if (!text) continue;
    keys[i].present = true;
    keys[i].numeric = absl::SimpleAtod(*text, &keys[i].number);
    keys[i].text = *std::move(text);
  }
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    const SortKey &x = keys[a], &y = keys[b];
    if (!x.present || !y.present) return x.present && !y.present;
    const int cmp = x.numeric && y.numeric
                        ? (x.number < y.number ? -1 : (x.number > y.number ? 1 : 0))
                        : (x.text < y.text ? -1 : (x.text == y.text ? 0 : 1));
    return descending ? cmp > 0 : cmp < 0;
  });
  return order;
}

void OrderRows(std::vector<v1::ResultRow>& rows, const std::string& key) {
  if (key.empty()) return;
  std::vector<v1::ResultRow> sorted;
  sorted.reserve(rows.size());
  for (int i : RowOrder(rows, key)) sorted.push_back(std::move(rows[i]));
  rows = std::move(sorted);
}

void ResultColumns::Add(const v1::ResultRow& row) {
  for (const auto& [k, v] : row.params()) params_.insert(k);
  for (const auto& [k, v] : row.values()) values_.insert(k);
}

std::vector<std::string> ResultColumns::Names() const {
  std::vector<std::string> names = {"trial", "stage", "job", "state"};
  names.insert(names.end(), params_.begin(), params_.end());
  names.insert(names.end(), values_.begin(), values_.end());
  return names;
}

bool ResultColumns::Has(const std::string& key) const {
  return params_.count(key) > 0 || values_.count(key) > 0 || key == "trial" || key == "stage" ||
         key == "state" || key == "job";
}

}  // namespace stitchlab
