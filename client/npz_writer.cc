#include "client/npz_writer.h"

#include <zlib.h>

#include <fstream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"

namespace stitchlab::client {
namespace {

void Put16(std::string& out, uint16_t v) {
  out.push_back(static_cast<char>(v & 0xff));
  out.push_back(static_cast<char>(v >> 8));
}
void Put32(std::string& out, uint32_t v) {
  Put16(out, static_cast<uint16_t>(v & 0xffff));
  Put16(out, static_cast<uint16_t>(v >> 16));
}

// The .npy header: magic, version 1.0, and a dict padded so the data starts 64-byte aligned.
std::string NpyHeader(const std::string& dtype, const std::vector<int64_t>& shape) {
  std::string dims = absl::StrJoin(shape, ", ");
  if (shape.size() == 1) dims += ",";
  std::string dict =
      absl::StrCat("{'descr': '", dtype, "', 'fortran_order': False, 'shape': (", dims, "), }");
  const size_t unpadded = 10 + dict.size() + 1;
  dict.append((64 - unpadded % 64) % 64, ' ');
  dict.push_back('\n');
  std::string header("\x93NUMPY\x01\x00", 8);
  Put16(header, static_cast<uint16_t>(dict.size()));
  return header + dict;
}

}  // namespace

void NpzWriter::Add(const std::string& name, const std::string& dtype,
                    const std::vector<int64_t>& shape, const void* data, size_t bytes) {
  std::string npy = NpyHeader(dtype, shape);
  npy.append(static_cast<const char*>(data), bytes);
  entries_.push_back({name, std::move(npy)});
}

void NpzWriter::AddFloat32(const std::string& name, const std::vector<int64_t>& shape,
                           const std::vector<float>& values) {
  Add(name, "<f4", shape, values.data(), values.size() * sizeof(float));
}

void NpzWriter::AddInt32(const std::string& name, const std::vector<int64_t>& shape,
                         const std::vector<int32_t>& values) {
  Add(name, "<i4", shape, values.data(), values.size() * sizeof(int32_t));
}

void NpzWriter::AddBool(const std::string& name, const std::vector<int64_t>& shape,
                        const std::vector<bool>& values) {
  std::vector<uint8_t> bytes(values.begin(), values.end());
  Add(name, "|b1", shape, bytes.data(), bytes.size());
}

absl::Status NpzWriter::Write(const std::string& path) const {
  // A zip archive with stored (uncompressed) members: local headers, data, central directory.
  std::string zip, directory;
  for (const Entry& e : entries_) {
    const std::string file = e.name + ".npy";
    const uint32_t crc = static_cast<uint32_t>(crc32(
        0, reinterpret_cast<const Bytef*>(e.bytes.data()), static_cast<uInt>(e.bytes.size())));
    const uint32_t offset = static_cast<uint32_t>(zip.size());
    const uint32_t size = static_cast<uint32_t>(e.bytes.size());
    std::string local;
    Put32(local, 0x04034b50);
    Put16(local, 20);    // version needed
    Put16(local, 0);     // flags
    Put16(local, 0);     // stored
    Put16(local, 0);     // time
    Put16(local, 0x21);  // date: 1980-01-01
    Put32(local, crc);
    Put32(local, size);
    Put32(local, size);
    Put16(local, static_cast<uint16_t>(file.size()));
    Put16(local, 0);
    zip += local + file + e.bytes;
    Put32(directory, 0x02014b50);
    Put16(directory, 20);
    Put16(directory, 20);
    Put16(directory, 0);
    Put16(directory, 0);
    Put16(directory, 0);
    Put16(directory, 0x21);
    Put32(directory, crc);
    Put32(directory, size);
    Put32(directory, size);
    Put16(directory, static_cast<uint16_t>(file.size()));
    Put16(directory, 0);  // extra
    Put16(directory, 0);  // comment
    Put16(directory, 0);  // disk
    Put16(directory, 0);  // internal attributes
    Put32(directory, 0);  // external attributes
    Put32(directory, offset);
    directory += file;
  }
  const uint32_t directory_offset = static_cast<uint32_t>(zip.size());
  zip += directory;
  Put32(zip, 0x06054b50);
  Put16(zip, 0);
  Put16(zip, 0);
  Put16(zip, static_cast<uint16_t>(entries_.size()));
  Put16(zip, static_cast<uint16_t>(entries_.size()));
  Put32(zip, static_cast<uint32_t>(directory.size()));
  Put32(zip, directory_offset);
  Put16(zip, 0);
  std::ofstream out(path, std::ios::binary);
  out.write(zip.data(), static_cast<std::streamsize>(zip.size()));
  out.close();
  if (!out) return absl::UnavailableError("cannot write " + path);
  return absl::OkStatus();
}

absl::Status WriteDatasetNpz(const v1::Dataset& dataset, const std::string& path) {
  const int64_t n = dataset.trajectories_size(), d = dataset.state_dim();
  if (d <= 0) return absl::InvalidArgumentError("dataset: state_dim must be positive");
  int64_t max_length = 0;
  for (const auto& t : dataset.trajectories()) {
    if (t.length() <= 0 || t.states_size() != t.length() * d) {
      return absl::DataLossError(absl::StrCat("dataset: a trajectory of length ", t.length(),
                                              " holds ", t.states_size(), " floats"));
    }
    max_length = std::max<int64_t>(max_length, t.length());
  }
  std::vector<float> states;
  states.reserve(static_cast<size_t>(n * max_length * d));
  std::vector<int32_t> lengths, starts, goals;
  std::vector<bool> succeeded, primitives;
  const int64_t universe = dataset.primitive_universe();
  for (const auto& t : dataset.trajectories()) {
    states.insert(states.end(), t.states().begin(), t.states().end());
    for (int64_t k = t.length(); k < max_length; ++k) {
      states.insert(states.end(), t.states().end() - d, t.states().end());
    }
    lengths.push_back(t.length());
    starts.push_back(t.start());
    goals.push_back(t.goal());
    succeeded.push_back(t.succeeded());
    std::vector<bool> row(static_cast<size_t>(universe), false);
    for (int32_t id : t.primitives()) {
      if (id < 0 || id >= universe) {
        return absl::DataLossError(
            absl::StrCat("dataset: primitive ", id, " outside [0, ", universe, ")"));
      }
      row[static_cast<size_t>(id)] = true;
    }
    primitives.insert(primitives.end(), row.begin(), row.end());
  }
  NpzWriter npz;
  npz.AddFloat32("states", {n, max_length, d}, states);
  npz.AddInt32("lengths", {n}, lengths);
  npz.AddBool("succeeded", {n}, succeeded);
  npz.AddBool("primitives", {n, universe}, primitives);
  npz.AddInt32("start", {n}, starts);
  npz.AddInt32("goal", {n}, goals);
  return npz.Write(path);
}

}  // namespace stitchlab::client
