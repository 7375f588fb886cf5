#pragma once

// What the sweep-file tests share: a valid pipeline to extend, and shorthands that parse a
// sweep text as the file "t.yaml" and expect it to succeed or fail.

#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "gtest/gtest.h"
#include "sweep/sweep_file.h"

namespace stitchlab::sweep_text {

// A valid three-stage pipeline; tests append parameters, zip and random sections.
inline constexpr char kPipeline[] = R"(name: t
stages:
  collect:
    kind: collect
    count: 50
    task: {kind: maze, maze: {size: 5}}
    seed: 0
  train:
    kind: train
    after: [collect]
    model: {architecture: eqnet, eqnet: {channels: 64, depth: 8}}
    train: {steps: 3000}
  sample: {kind: sample, after: train, count: 200}
)";

// kPipeline with the first occurrence of `from` replaced by `to`.
inline std::string PipelineWith(const std::string& from, const std::string& to) {
  std::string text = kPipeline;
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

inline v1::SweepSpec Parse(const std::string& text) {
  absl::StatusOr<v1::SweepSpec> spec = ParseSweepText(text, "t.yaml");
  EXPECT_TRUE(spec.ok()) << spec.status();
  return spec.ok() ? *spec : v1::SweepSpec();
}

inline std::string ErrorOf(const std::string& text) {
  absl::StatusOr<v1::SweepSpec> spec = ParseSweepText(text, "t.yaml");
  EXPECT_FALSE(spec.ok());
  if (spec.ok()) return "";
  EXPECT_EQ(spec.status().code(), absl::StatusCode::kInvalidArgument);
  return std::string(spec.status().message());
}

// "t.yaml:LINE:COL" of the first occurrence of `needle` in `text` (1-based).
inline std::string Where(const std::string& text, const std::string& needle) {
  const size_t at = text.find(needle);
  EXPECT_NE(at, std::string::npos) << needle;
  const size_t line_start =
      text.rfind('\n', at) == std::string::npos ? 0 : text.rfind('\n', at) + 1;
  int line = 1;
  for (size_t i = 0; i < at; ++i) line += text[i] == '\n';
  return absl::StrCat("t.yaml:", line, ":", at - line_start + 1);
}

}  // namespace stitchlab::sweep_text
