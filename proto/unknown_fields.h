#pragma once

#include <optional>
#include <string>

#include "google/protobuf/message.h"

namespace stitchlab {

// The first field or enum value in `message`, recursively, that this binary's generated code
// does not know: what a newer peer set (a coordinator built with fields this worker predates).
// As "train.model: field 8" or "train.model.architecture: value 4"; nullopt when every field
// and value is known. A worker runs no job whose spec it cannot read whole, since ignoring an
// unknown field would run a different experiment under the job's id.
std::optional<std::string> FirstUnknownField(const google::protobuf::Message& message);

}  // namespace stitchlab
