#include "proto/names.h"

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"

namespace stitchlab {
namespace {

// "JobState" → "JOB_STATE_".
std::string EnumPrefix(const google::protobuf::EnumDescriptor* type) {
  std::string prefix;
  for (char c : type->name()) {
    if (absl::ascii_isupper(c) && !prefix.empty()) prefix += '_';
    prefix += absl::ascii_toupper(c);
  }
  return prefix + "_";
}

}  // namespace

std::string ShortEnumName(const google::protobuf::EnumValueDescriptor* value) {
  if (value == nullptr) return "?";
  std::string name = value->name();
  const std::string prefix = EnumPrefix(value->type());
  if (absl::StartsWith(name, prefix)) name = name.substr(prefix.size());
  return absl::AsciiStrToLower(name);
}

std::string StateName(v1::JobState state) {
  return ShortEnumName(v1::JobState_descriptor()->FindValueByNumber(state));
}

std::string KindName(v1::JobKind kind) {
  return ShortEnumName(v1::JobKind_descriptor()->FindValueByNumber(kind));
}

std::optional<int> ParseEnumName(const google::protobuf::EnumDescriptor* type,
                                 const std::string& name) {
  const std::string upper = absl::AsciiStrToUpper(name);
  const std::string prefix = EnumPrefix(type);
  for (int i = 0; i < type->value_count(); ++i) {
    const google::protobuf::EnumValueDescriptor* value = type->value(i);
    if (absl::EndsWith(value->name(), "_UNSPECIFIED")) continue;
    if (value->name() == upper || value->name() == prefix + upper) return value->number();
  }
  return std::nullopt;
}

}  // namespace stitchlab
