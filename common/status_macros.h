#pragma once

#include "absl/status/status.h"
#include "absl/status/statusor.h"

// Propagates a non-OK absl::Status from the enclosing function.
#define STITCHLAB_RETURN_IF_ERROR(expr)                    \
  do {                                                     \
    ::absl::Status stitchlab_status_ = (expr);             \
    if (!stitchlab_status_.ok()) return stitchlab_status_; \
  } while (0)

#define STITCHLAB_CONCAT_INNER(a, b) a##b
#define STITCHLAB_CONCAT(a, b) STITCHLAB_CONCAT_INNER(a, b)

// `STITCHLAB_ASSIGN_OR_RETURN(auto x, F());` binds the value of an OK StatusOr or returns its
// error.
#define STITCHLAB_ASSIGN_OR_RETURN(lhs, expr) \
  STITCHLAB_ASSIGN_OR_RETURN_IMPL(STITCHLAB_CONCAT(stitchlab_or_, __LINE__), lhs, expr)
#define STITCHLAB_ASSIGN_OR_RETURN_IMPL(tmp, lhs, expr) \
  auto tmp = (expr);                                    \
  if (!tmp.ok()) return tmp.status();                   \
  lhs = std::move(tmp).value()
