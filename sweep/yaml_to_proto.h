#pragma once

// Conversion of YAML trees into protobuf messages by reflection, for sweep files. Errors name the
// offending field by its dotted path ("model.unet.dim_mults[2]"); the caller maps the path back to
// a line of the file, since cloned and synthesised YAML nodes carry no marks.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "google/protobuf/descriptor.h"
#include "google/protobuf/message.h"
#include "yaml-cpp/yaml.h"

namespace stitchlab {

// A problem found while converting. `field` is the dotted path from the converted root; `at_key`
// says the key itself is wrong (an unknown or repeated field name), not its value.
struct YamlFieldError {
  std::string field;
  std::string message;
  bool at_key = false;
};

// "a.b[2].c" → {"a", "b", "[2]", "c"}, and back.
std::vector<std::string> SplitFieldPath(const std::string& path);
std::string JoinFieldPath(const std::vector<std::string>& segments);

// The field names of `type` in declaration order, comma-separated.
std::string FieldNames(const google::protobuf::Descriptor* type);

// An error message when `segments` does not name a field of `type` (every segment but the last a
// singular message field); nullopt when it does.
std::optional<std::string> CheckFieldPath(const google::protobuf::Descriptor* type,
                                          const std::vector<std::string>& segments);

// Fills `message` from the map `node` (null = empty). The top-level keys in `skip` are ignored
// (they are listed among the valid names in unknown-field errors).
std::optional<YamlFieldError> YamlToMessage(const YAML::Node& node,
                                            const std::vector<std::string>& skip,
                                            google::protobuf::Message* message);

// Sets (or, for a repeated field, appends) the scalar `node` to `field` of `message`, checking its
// type and range; returns an error message or nullopt.
std::optional<std::string> ScalarToField(const YAML::Node& node,
                                         const google::protobuf::FieldDescriptor* field,
                                         google::protobuf::Message* message);

// Typed scalar readers; each returns an error message or nullopt.
std::optional<std::string> YamlToInt64(const YAML::Node& node, int64_t lo, int64_t hi,
                                       int64_t* out);
std::optional<std::string> YamlToUint64(const YAML::Node& node, uint64_t* out);
std::optional<std::string> YamlToDouble(const YAML::Node& node, double* out);

// The mark of the node at `segments` below `root` (with `key`, of the map key naming the last
// segment; a null value reports its key), or nullopt when no such node exists.
std::optional<YAML::Mark> FindMark(const YAML::Node& root, const std::vector<std::string>& segments,
                                   bool key);

// A map's value for `key` without creating it; sets `*key_node` when given and found.
std::optional<YAML::Node> MapLookup(const YAML::Node& map, const std::string& key,
                                    YAML::Node* key_node = nullptr);

// Scalars as written, other nodes in YAML flow style ("[1, 2, 4]").
std::string NodeText(const YAML::Node& node);

// "a map", "a sequence", "null", ...
std::string NodeTypeName(const YAML::Node& node);

}  // namespace stitchlab
