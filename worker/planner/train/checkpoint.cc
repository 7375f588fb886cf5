#include "worker/planner/train/checkpoint.h"

#include <cmath>
#include <cstring>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"

namespace stitchlab::planner {
namespace {

using torch::serialize::InputArchive;
using torch::serialize::OutputArchive;

constexpr char kMagic[8] = {'S', 'T', 'L', 'B', 'C', 'K', 'P', 'T'};
constexpr size_t kHeaderSize = 24;  // magic, payload length, payload FNV-1a-64.
constexpr int64_t kFormatVersion = 1;

uint64_t Fnv1a64(std::string_view bytes) {
  uint64_t hash = 14695981039346656037ull;
  for (const char c : bytes) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 1099511628211ull;
  }
  return hash;
}

void PutU64(uint64_t value, char* out) {
  for (int i = 0; i < 8; ++i) out[i] = static_cast<char>((value >> (8 * i)) & 0xff);
}

uint64_t GetU64(const char* in) {
  uint64_t value = 0;
  for (int i = 0; i < 8; ++i)
    value |= static_cast<uint64_t>(static_cast<unsigned char>(in[i])) << (8 * i);
  return value;
}

torch::Tensor BytesTensor(std::string_view bytes) {
  torch::Tensor tensor = torch::empty({static_cast<int64_t>(bytes.size())}, torch::kUInt8);
  if (!bytes.empty()) std::memcpy(tensor.data_ptr(), bytes.data(), bytes.size());
  return tensor;
}

std::string TensorBytes(const torch::Tensor& tensor) {
  const torch::Tensor bytes = tensor.to(torch::kUInt8).contiguous();
  return std::string(static_cast<const char*>(bytes.data_ptr()), bytes.numel());
}

void WriteNamed(const NamedTensors& tensors, OutputArchive& archive) {
  std::vector<std::string> names;
  for (size_t i = 0; i < tensors.size(); ++i) {
    names.push_back(tensors[i].first);
    archive.write(absl::StrCat("t", i), tensors[i].second.detach());
  }
  archive.write("names", c10::IValue(absl::StrJoin(names, "\n")));
}

NamedTensors ReadNamed(InputArchive& archive) {
  c10::IValue joined;
  archive.read("names", joined);
  const std::string names = joined.toStringRef();
  NamedTensors tensors;
  if (names.empty()) return tensors;
  for (const std::string& name : std::vector<std::string>(absl::StrSplit(names, '\n'))) {
    torch::Tensor tensor;
    archive.read(absl::StrCat("t", tensors.size()), tensor);
    tensors.emplace_back(name, tensor.detach());
  }
  return tensors;
}

int64_t ReadInt(InputArchive& archive, const char* key) {
  c10::IValue value;
  archive.read(key, value);
  return value.toInt();
}

double ReadDouble(InputArchive& archive, const char* key) {
  c10::IValue value;
  archive.read(key, value);
  return value.toDouble();
}

bool ReadBool(InputArchive& archive, const char* key) {
  c10::IValue value;
  archive.read(key, value);
  return value.toBool();
}

void WriteOptions(const Checkpoint& c, OutputArchive& archive) {
  const auto put = [&archive](const char* key, c10::IValue value) { archive.write(key, value); };
  put("diffusion_schedule", static_cast<int64_t>(c.diffusion.schedule));
  put("diffusion_form", static_cast<int64_t>(c.diffusion.form));
  put("diffusion_train_steps", c.diffusion.train_steps);
  put("diffusion_prediction", static_cast<int64_t>(c.diffusion.prediction));
  put("diffusion_time_scale", c.diffusion.time_scale);
  const TrainOptions& t = c.train;
  put("train_steps", t.steps);
  put("train_batch_size", t.batch_size);
  put("train_learning_rate", t.learning_rate);
  put("train_warmup_steps", t.warmup_steps);
  put("train_weight_decay", t.weight_decay);
  put("train_grad_clip", t.grad_clip);
  put("train_ema_rate", t.ema_rate);
  put("train_horizon", t.horizon);
  put("train_skip", t.skip);
  put("train_shift_augmentation", t.shift_augmentation);
  put("train_normalize", t.normalize);
  put("train_fixed_first_states", t.fixed_first_states);
  put("train_fixed_last_states", t.fixed_last_states);
  put("train_seed", static_cast<int64_t>(t.seed));
  put("train_endpoint_conditions", t.endpoint_conditions);
  put("train_inpaint_endpoint_conditions", t.inpaint_endpoint_conditions);
  put("train_start_windows", t.start_windows);
}

void ReadOptions(InputArchive& archive, Checkpoint& c) {
  c.diffusion.schedule = static_cast<Schedule>(ReadInt(archive, "diffusion_schedule"));
  c.diffusion.form = static_cast<TimeForm>(ReadInt(archive, "diffusion_form"));
  c.diffusion.train_steps = ReadInt(archive, "diffusion_train_steps");
  c.diffusion.prediction = static_cast<Prediction>(ReadInt(archive, "diffusion_prediction"));
  // Absent from checkpoints written before the option: their networks were given t itself.
  c10::IValue time_scale;
  c.diffusion.time_scale =
      archive.try_read("diffusion_time_scale", time_scale) ? time_scale.toDouble() : 1.0;
  TrainOptions& t = c.train;
  t.steps = ReadInt(archive, "train_steps");
  t.batch_size = ReadInt(archive, "train_batch_size");
  t.learning_rate = ReadDouble(archive, "train_learning_rate");
  // Absent from checkpoints written before the option: no warm-up.
  c10::IValue warmup;
  t.warmup_steps = archive.try_read("train_warmup_steps", warmup) ? warmup.toInt() : 0;
  t.weight_decay = ReadDouble(archive, "train_weight_decay");
  t.grad_clip = ReadDouble(archive, "train_grad_clip");
  t.ema_rate = ReadDouble(archive, "train_ema_rate");
  t.horizon = ReadInt(archive, "train_horizon");
  t.skip = ReadInt(archive, "train_skip");
  t.shift_augmentation = ReadBool(archive, "train_shift_augmentation");
  t.normalize = ReadBool(archive, "train_normalize");
  t.fixed_first_states = ReadInt(archive, "train_fixed_first_states");
  // Absent from checkpoints written before the option: own-end conditions only.
  c10::IValue endpoints;
  t.endpoint_conditions =
      archive.try_read("train_endpoint_conditions", endpoints) ? endpoints.toDouble() : 0.0;
  c10::IValue start_windows;
  t.start_windows =
      archive.try_read("train_start_windows", start_windows) ? start_windows.toDouble() : 0.0;
  c10::IValue inpaint;
  t.inpaint_endpoint_conditions =
      archive.try_read("train_inpaint_endpoint_conditions", inpaint) && inpaint.toBool();
  t.fixed_last_states = ReadInt(archive, "train_fixed_last_states");
  t.seed = static_cast<uint64_t>(ReadInt(archive, "train_seed"));
}

}  // namespace

absl::StatusOr<std::string> EncodeCheckpoint(const Checkpoint& checkpoint) {
  std::ostringstream payload;
  try {
    OutputArchive archive;
    archive.write("format_version", c10::IValue(kFormatVersion));
    archive.write("model_config", BytesTensor(checkpoint.model_config));
    WriteOptions(checkpoint, archive);
    archive.write("step", c10::IValue(checkpoint.step));
    archive.write("normalizer_min", checkpoint.normalizer.min());
    archive.write("normalizer_max", checkpoint.normalizer.max());
    OutputArchive weights, ema;
    WriteNamed(checkpoint.weights, weights);
    WriteNamed(checkpoint.ema, ema);
    archive.write("weights", weights);
    archive.write("ema", ema);
    archive.write("optimizer_state", BytesTensor(checkpoint.optimizer_state));
    archive.write("rng_state", checkpoint.rng_state);
    archive.save_to(payload);
  } catch (const c10::Error& error) {
    return absl::InternalError(
        absl::StrCat("checkpoint: serialisation failed: ", error.what_without_backtrace()));
  }
  const std::string body = payload.str();
  std::string bytes(kHeaderSize, '\0');
  std::memcpy(bytes.data(), kMagic, sizeof(kMagic));
  PutU64(body.size(), bytes.data() + 8);
  PutU64(Fnv1a64(body), bytes.data() + 16);
  return bytes + body;
}

absl::StatusOr<Checkpoint> DecodeCheckpoint(std::string_view bytes) {
  if (bytes.size() < kHeaderSize || std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) {
    return absl::DataLossError(absl::StrCat("checkpoint: not a stitchlab checkpoint (",
                                            bytes.size(), " bytes, bad header)"));
  }
  const uint64_t length = GetU64(bytes.data() + 8);
  const std::string_view body = bytes.substr(kHeaderSize);
  if (length != body.size()) {
    return absl::DataLossError(absl::StrCat("checkpoint: payload is ", body.size(),
                                            " bytes, header says ", length, " (truncated?)"));
  }
  if (Fnv1a64(body) != GetU64(bytes.data() + 16)) {
    return absl::DataLossError("checkpoint: payload checksum mismatch (corrupt bytes)");
  }
  Checkpoint checkpoint;
  try {
    InputArchive archive;
    archive.load_from(body.data(), body.size());
    const int64_t version = ReadInt(archive, "format_version");
    if (version != kFormatVersion) {
      return absl::DataLossError(absl::StrCat("checkpoint: unknown format_version ", version));
    }
    torch::Tensor model_config, optimizer_state;
    archive.read("model_config", model_config);
    checkpoint.model_config = TensorBytes(model_config);
    ReadOptions(archive, checkpoint);
    const DiffusionOptions& d = checkpoint.diffusion;
    if (static_cast<int>(d.schedule) < 0 || static_cast<int>(d.schedule) > 1 ||
        static_cast<int>(d.form) < 0 || static_cast<int>(d.form) > 1 ||
        static_cast<int>(d.prediction) < 0 || static_cast<int>(d.prediction) > 1) {
      return absl::DataLossError("checkpoint: unknown diffusion schedule, form or prediction");
    }
    if (!(d.time_scale > 0) || !std::isfinite(d.time_scale)) {
      return absl::DataLossError("checkpoint: diffusion time_scale is not a positive number");
    }
    checkpoint.step = ReadInt(archive, "step");
    torch::Tensor min, max;
    archive.read("normalizer_min", min);
    archive.read("normalizer_max", max);
    absl::StatusOr<Normalizer> normalizer = Normalizer::FromBounds(min, max);
    if (!normalizer.ok()) {
      return absl::DataLossError(absl::StrCat("checkpoint: ", normalizer.status().message()));
    }
    checkpoint.normalizer = *std::move(normalizer);
    InputArchive weights, ema;
    archive.read("weights", weights);
    archive.read("ema", ema);
    checkpoint.weights = ReadNamed(weights);
    checkpoint.ema = ReadNamed(ema);
    archive.read("optimizer_state", optimizer_state);
    checkpoint.optimizer_state = TensorBytes(optimizer_state);
    archive.read("rng_state", checkpoint.rng_state);
    if (checkpoint.rng_state.scalar_type() != torch::kUInt8 ||
        checkpoint.weights.size() != checkpoint.ema.size()) {
      return absl::DataLossError("checkpoint: inconsistent rng_state or EMA weights");
    }
  } catch (const std::exception& error) {  // c10::Error and the unpickler's std:: errors.
    const auto* c10_error = dynamic_cast<const c10::Error*>(&error);
    return absl::DataLossError(
        absl::StrCat("checkpoint: unreadable archive: ",
                     c10_error != nullptr ? c10_error->what_without_backtrace() : error.what()));
  }
  return checkpoint;
}

NamedTensors ModuleState(const torch::nn::Module& module) {
  NamedTensors state;
  for (const auto& item : module.named_parameters(/*recurse=*/true)) {
    state.emplace_back(item.key(), item.value().detach().clone());
  }
  for (const auto& item : module.named_buffers(/*recurse=*/true)) {
    state.emplace_back(item.key(), item.value().detach().clone());
  }
  return state;
}

absl::Status LoadModuleState(const NamedTensors& state, torch::nn::Module& module) {
  std::vector<std::pair<std::string, torch::Tensor>> targets;
  for (const auto& item : module.named_parameters(true))
    targets.emplace_back(item.key(), item.value());
  for (const auto& item : module.named_buffers(true))
    targets.emplace_back(item.key(), item.value());
  if (targets.size() != state.size()) {
    return absl::InvalidArgumentError(absl::StrCat("weights: the model has ", targets.size(),
                                                   " tensors, the state ", state.size()));
  }
  for (size_t i = 0; i < targets.size(); ++i) {
    const auto& [name, target] = targets[i];
    const auto& [stored_name, stored] = state[i];
    if (name != stored_name || target.sizes() != stored.sizes()) {
      return absl::InvalidArgumentError(
          absl::StrCat("weights: model tensor ", i, " '", name, "' [",
                       absl::StrJoin(target.sizes(), ", "), "] does not match stored '",
                       stored_name, "' [", absl::StrJoin(stored.sizes(), ", "), "]"));
    }
  }
  torch::NoGradGuard no_grad;
  for (size_t i = 0; i < targets.size(); ++i) targets[i].second.copy_(state[i].second);
  return absl::OkStatus();
}

}  // namespace stitchlab::planner
