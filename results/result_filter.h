#pragma once

#include <optional>
#include <set>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "stitchlab/v1/service.pb.h"

namespace stitchlab {

// `results --filter` expressions: clauses `KEY OP VALUE` joined by `,` or ` and `, OP one of
// == != < <= > >=. KEY names a trial parameter (e.g. train.model.architecture), a result value
// (e.g. completion), or one of stage, state, trial, job. Values compare as numbers when both
// sides are numbers, else as text. A row lacking KEY does not match.
class ResultFilter {
 public:
  static absl::StatusOr<ResultFilter> Parse(const std::string& expression);
  bool Matches(const v1::ResultRow& row) const;

 private:
  struct Clause {
    std::string key;
    std::string op;
    std::string value;
  };
  std::vector<Clause> clauses_;
};

// The columns of a result table, as `stitchlab results` and the dashboard show them: trial,
// stage, job, state, then every parameter and every value some added row has, each in name
// order.
class ResultColumns {
 public:
  void Add(const v1::ResultRow& row);
  std::vector<std::string> Names() const;
  bool Has(const std::string& key) const;
  bool IsValue(const std::string& key) const { return values_.count(key) > 0; }

 private:
  std::set<std::string> params_, values_;
};

// The text of `key` in `row` (parameter, value or special column), or nullopt.
std::optional<std::string> Lookup(const v1::ResultRow& row, const std::string& key);

// Sorts rows by `key` ("-key" for descending); numbers numerically, rows lacking it last;
// stable. RowOrder gives the same order as indices, leaving `rows` as they are.
void OrderRows(std::vector<v1::ResultRow>& rows, const std::string& key);
std::vector<int> RowOrder(const std::vector<v1::ResultRow>& rows, const std::string& key);

}  // namespace stitchlab
