#include "sweep/yaml_to_proto.h"

#include <algorithm>
#include <limits>
#include <set>

#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "proto/names.h"

namespace stitchlab {
namespace {

using google::protobuf::Descriptor;
using google::protobuf::EnumDescriptor;
using google::protobuf::FieldDescriptor;
using google::protobuf::Message;
using google::protobuf::Reflection;

// Quoted scalars carry the non-specific tag "!"; they are strings, never numbers or booleans.
bool IsQuoted(const YAML::Node& node) { return node.Tag() == "!"; }

std::string Got(const YAML::Node& node) {
  if (!node.IsScalar()) return NodeTypeName(node);
  return IsQuoted(node) ? absl::StrCat("the string \"", node.Scalar(), "\"")
                        : absl::StrCat("'", node.Scalar(), "'");
}

std::string EnumNames(const EnumDescriptor* type) {
  std::vector<std::string> names;
  for (int i = 0; i < type->value_count(); ++i) {
    const std::string name = ShortEnumName(type->value(i));
    if (name != "unspecified") names.push_back(name);
  }
  return absl::StrJoin(names, ", ");
}

std::optional<std::string> ToBool(const YAML::Node& node, bool* out) {
  const std::string lower = node.IsScalar() ? absl::AsciiStrToLower(node.Scalar()) : "";
  if (node.IsScalar() && !IsQuoted(node) && (lower == "true" || lower == "false")) {
    *out = lower == "true";
    return std::nullopt;
  }
  return absl::StrCat("expected true or false, got ", Got(node));
}

std::optional<YamlFieldError> Fill(const YAML::Node& node, const std::string& path,
                                   const std::vector<std::string>& skip, Message* message) {
  const Descriptor* type = message->GetDescriptor();
  if (node.IsNull()) return std::nullopt;
  if (!node.IsMap()) {
    return YamlFieldError{path, absl::StrCat("expected a map of ", type->name(), " fields, got ",
                                             NodeTypeName(node))};
  }
  const Reflection* reflection = message->GetReflection();
  std::set<std::string> seen;
  for (auto it = node.begin(); it != node.end(); ++it) {
    const YAML::Node value = it->second;
    const std::string name = it->first.IsScalar() ? it->first.Scalar() : "";
    const std::string field_path = path.empty() ? name : absl::StrCat(path, ".", name);
    if (!seen.insert(name).second) return YamlFieldError{field_path, "set twice", true};
    if (std::find(skip.begin(), skip.end(), name) != skip.end()) continue;
    const FieldDescriptor* field = type->FindFieldByName(name);
    if (field == nullptr) {
      std::string valid = absl::StrJoin(skip, ", ");
      if (!valid.empty() && type->field_count() > 0) valid += ", ";
      return YamlFieldError{field_path,
                            absl::StrCat("unknown field '", name, "' of ", type->name(),
                                         " (valid: ", valid, FieldNames(type), ")"),
                            true};
    }
    if (field->is_map()) return YamlFieldError{field_path, "map fields are not supported"};
    if (field->is_repeated()) {
      if (value.IsNull()) continue;
      if (!value.IsSequence()) {
        return YamlFieldError{field_path,
                              absl::StrCat("expected a sequence, got ", NodeTypeName(value))};
      }
      for (size_t i = 0; i < value.size(); ++i) {
        const std::string item_path = absl::StrCat(field_path, "[", i, "]");
        if (field->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE) {
          if (auto error = Fill(value[i], item_path, {}, reflection->AddMessage(message, field))) {
            return error;
          }
        } else if (auto error = ScalarToField(value[i], field, message)) {
          return YamlFieldError{item_path, *error};
        }
      }
    } else if (field->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE) {
      if (auto error = Fill(value, field_path, {}, reflection->MutableMessage(message, field))) {
        return error;
      }
    } else if (auto error = ScalarToField(value, field, message)) {
      return YamlFieldError{field_path, *error};
    }
  }
  return std::nullopt;
}

}  // namespace

std::vector<std::string> SplitFieldPath(const std::string& path) {
  std::vector<std::string> segments;
  if (path.empty()) return segments;
  std::string current;
  bool after_index = false;  // the previous segment was "[i]", so no name is pending
  for (size_t i = 0; i < path.size(); ++i) {
    const char c = path[i];
    if (c == '.' || c == '[') {
      if (!after_index) segments.push_back(current);
      current.clear();
      after_index = false;
      if (c == '[') {
        const size_t close = path.find(']', i);
        const size_t end = close == std::string::npos ? path.size() - 1 : close;
        segments.push_back(path.substr(i, end - i + 1));
        i = end;
        after_index = true;
      }
    } else {
      current += c;
      after_index = false;
    }
  }
  if (!after_index) segments.push_back(current);
  return segments;
}

std::string JoinFieldPath(const std::vector<std::string>& segments) {
  std::string path;
  for (const std::string& segment : segments) {
    if (!path.empty() && (segment.empty() || segment[0] != '[')) path += '.';
    path += segment;
  }
  return path;
}

std::string FieldNames(const Descriptor* type) {
  std::vector<std::string> names;
  for (int i = 0; i < type->field_count(); ++i) names.push_back(type->field(i)->name());
  return absl::StrJoin(names, ", ");
}

std::optional<std::string> CheckFieldPath(const Descriptor* type,
                                          const std::vector<std::string>& segments) {
  if (segments.empty()) return "names no field";
  for (size_t i = 0; i < segments.size(); ++i) {
    const std::string& segment = segments[i];
    if (!segment.empty() && segment[0] == '[') {
      return absl::StrCat("indices such as ", segment, " are not supported here");
    }
    const FieldDescriptor* field = type->FindFieldByName(segment);
    if (field == nullptr) {
      return absl::StrCat("unknown field '", segment, "' of ", type->name(),
                          " (valid: ", FieldNames(type), ")");
    }
    if (i + 1 == segments.size()) break;
    if (field->is_repeated() || field->cpp_type() != FieldDescriptor::CPPTYPE_MESSAGE) {
      return absl::StrCat("'", segment, "' is not a message, so it has no field '", segments[i + 1],
                          "'");
    }
    type = field->message_type();
  }
  return std::nullopt;
}

std::optional<YamlFieldError> YamlToMessage(const YAML::Node& node,
                                            const std::vector<std::string>& skip,
                                            Message* message) {
  return Fill(node, "", skip, message);
}

std::optional<std::string> YamlToInt64(const YAML::Node& node, int64_t lo, int64_t hi,
                                       int64_t* out) {
  int64_t value = 0;
  if (!node.IsScalar() || IsQuoted(node) || !absl::SimpleAtoi(node.Scalar(), &value)) {
    return absl::StrCat("expected an integer in [", lo, ", ", hi, "], got ", Got(node));
  }
  if (value < lo || value > hi) {
    return absl::StrCat("must be in [", lo, ", ", hi, "], got ", value);
  }
  *out = value;
  return std::nullopt;
}

std::optional<std::string> YamlToUint64(const YAML::Node& node, uint64_t* out) {
  if (!node.IsScalar() || IsQuoted(node) || !absl::SimpleAtoi(node.Scalar(), out)) {
    return absl::StrCat("expected a non-negative integer, got ", Got(node));
  }
  return std::nullopt;
}

std::optional<std::string> YamlToDouble(const YAML::Node& node, double* out) {
  if (node.IsScalar() && !IsQuoted(node)) {
    const std::string lower = absl::AsciiStrToLower(node.Scalar());
    if (lower == ".inf" || lower == "+.inf" || lower == "-.inf" || lower == ".nan") {
      *out = lower == ".nan"   ? std::numeric_limits<double>::quiet_NaN()
             : lower[0] == '-' ? -std::numeric_limits<double>::infinity()
                               : std::numeric_limits<double>::infinity();
      return std::nullopt;
    }
    if (absl::SimpleAtod(node.Scalar(), out)) return std::nullopt;
  }
  return absl::StrCat("expected a number, got ", Got(node));
}

std::optional<std::string> ScalarToField(const YAML::Node& node, const FieldDescriptor* field,
                                         Message* message) {
  const Reflection* r = message->GetReflection();
  const bool rep = field->is_repeated();
  switch (field->cpp_type()) {
    case FieldDescriptor::CPPTYPE_INT32:
    case FieldDescriptor::CPPTYPE_INT64: {
      const bool is32 = field->cpp_type() == FieldDescriptor::CPPTYPE_INT32;
      int64_t v = 0;
      if (auto error = YamlToInt64(node, is32 ? std::numeric_limits<int32_t>::min() : INT64_MIN,
                                   is32 ? std::numeric_limits<int32_t>::max() : INT64_MAX, &v)) {
        return error;
      }
      if (is32) {
        rep ? r->AddInt32(message, field, v) : r->SetInt32(message, field, v);
      } else {
        rep ? r->AddInt64(message, field, v) : r->SetInt64(message, field, v);
      }
      return std::nullopt;
    }
    case FieldDescriptor::CPPTYPE_UINT32:
    case FieldDescriptor::CPPTYPE_UINT64: {
      uint64_t v = 0;
      if (auto error = YamlToUint64(node, &v)) return error;
      if (field->cpp_type() == FieldDescriptor::CPPTYPE_UINT32) {
        if (v > std::numeric_limits<uint32_t>::max()) {
          return absl::StrCat("must be in [0, ", std::numeric_limits<uint32_t>::max(), "], got ",
                              v);
        }
        rep ? r->AddUInt32(message, field, v) : r->SetUInt32(message, field, v);
      } else {
        rep ? r->AddUInt64(message, field, v) : r->SetUInt64(message, field, v);
      }
      return std::nullopt;
    }
    case FieldDescriptor::CPPTYPE_DOUBLE:
    case FieldDescriptor::CPPTYPE_FLOAT: {
      double v = 0;
      if (auto error = YamlToDouble(node, &v)) return error;
      if (field->cpp_type() == FieldDescriptor::CPPTYPE_DOUBLE) {
        rep ? r->AddDouble(message, field, v) : r->SetDouble(message, field, v);
      } else {
        rep ? r->AddFloat(message, field, v) : r->SetFloat(message, field, v);
      }
      return std::nullopt;
    }
    case FieldDescriptor::CPPTYPE_BOOL: {
      bool v = false;
      if (auto error = ToBool(node, &v)) return error;
      rep ? r->AddBool(message, field, v) : r->SetBool(message, field, v);
      return std::nullopt;
    }
    case FieldDescriptor::CPPTYPE_STRING:
      if (!node.IsScalar()) return absl::StrCat("expected a string, got ", NodeTypeName(node));
      rep ? r->AddString(message, field, node.Scalar())
          : r->SetString(message, field, node.Scalar());
      return std::nullopt;
    case FieldDescriptor::CPPTYPE_ENUM: {
      const EnumDescriptor* type = field->enum_type();
      std::optional<int> v;
      if (node.IsScalar()) v = ParseEnumName(type, node.Scalar());
      if (!v) {
        return absl::StrCat("unknown ", type->name(), " ", Got(node), " (valid: ", EnumNames(type),
                            ")");
      }
      rep ? r->AddEnumValue(message, field, *v) : r->SetEnumValue(message, field, *v);
      return std::nullopt;
    }
    case FieldDescriptor::CPPTYPE_MESSAGE:
      break;
  }
  return absl::StrCat("expected a map of ", field->message_type()->name(), " fields, got ",
                      NodeTypeName(node));
}

std::optional<YAML::Mark> FindMark(const YAML::Node& root, const std::vector<std::string>& segments,
                                   bool key) {
  YAML::Node current = root;
  std::optional<YAML::Mark> key_mark;
  for (size_t i = 0; i < segments.size(); ++i) {
    const std::string& segment = segments[i];
    const YAML::Node& node = current;
    if (!segment.empty() && segment[0] == '[') {
      size_t index = 0;
      if (!node.IsSequence() || !absl::SimpleAtoi(segment.substr(1, segment.size() - 2), &index) ||
          index >= node.size()) {
        return std::nullopt;
      }
      current.reset(node[index]);
      key_mark.reset();
      continue;
    }
    YAML::Node key_node;
    std::optional<YAML::Node> value = MapLookup(node, segment, &key_node);
    if (!value) return std::nullopt;
    key_mark = key_node.Mark();
    if (key && i + 1 == segments.size()) return key_mark;
    current.reset(*value);
  }
  if (current.IsNull() && key_mark) return key_mark;
  return current.Mark();
}

std::optional<YAML::Node> MapLookup(const YAML::Node& map, const std::string& key,
                                    YAML::Node* key_node) {
  if (!map.IsMap()) return std::nullopt;
  for (auto it = map.begin(); it != map.end(); ++it) {
    if (it->first.IsScalar() && it->first.Scalar() == key) {
      if (key_node != nullptr) key_node->reset(it->first);
      return it->second;
    }
  }
  return std::nullopt;
}

std::string NodeText(const YAML::Node& node) {
  if (node.IsScalar()) return node.Scalar();
  if (node.IsNull()) return "null";
  YAML::Emitter emitter;
  emitter.SetMapFormat(YAML::Flow);
  emitter.SetSeqFormat(YAML::Flow);
  emitter << node;
  return emitter.c_str();
}

std::string NodeTypeName(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
      return "null";
    case YAML::NodeType::Scalar:
      return "a scalar";
    case YAML::NodeType::Sequence:
      return "a sequence";
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Undefined:
      break;
  }
  return "nothing";
}

}  // namespace stitchlab
