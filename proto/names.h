#pragma once

#include <optional>
#include <string>

#include "google/protobuf/descriptor.h"
#include "stitchlab/v1/job.pb.h"

namespace stitchlab {

// Short, user-facing names of enum values: JOB_STATE_SUCCEEDED → "succeeded",
// TASK_KIND_MAZE_GC → "maze_gc". The prefix is the enum type's name in UPPER_SNAKE form.
std::string ShortEnumName(const google::protobuf::EnumValueDescriptor* value);
std::string StateName(v1::JobState state);
std::string KindName(v1::JobKind kind);

// Parses a short or full, case-insensitive enum value name; nullopt if it names none.
std::optional<int> ParseEnumName(const google::protobuf::EnumDescriptor* type,
                                 const std::string& name);

}  // namespace stitchlab
