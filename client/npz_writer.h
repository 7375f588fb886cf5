#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "stitchlab/v1/dataset.pb.h"

namespace stitchlab::client {

// Writes NumPy .npz archives (a zip of .npy files, stored uncompressed) that numpy.load reads.
// Not thread-safe; one writer per file.
class NpzWriter {
 public:
  void AddFloat32(const std::string& name, const std::vector<int64_t>& shape,
                  const std::vector<float>& values);
  void AddInt32(const std::string& name, const std::vector<int64_t>& shape,
                const std::vector<int32_t>& values);
  void AddBool(const std::string& name, const std::vector<int64_t>& shape,
               const std::vector<bool>& values);
  absl::Status Write(const std::string& path) const;

 private:
  struct Entry {
    std::string name;   // without ".npy"
    std::string bytes;  // the whole .npy file
  };
  void Add(const std::string& name, const std::string& dtype, const std::vector<int64_t>& shape,
           const void* data, size_t bytes);
  std::vector<Entry> entries_;
};

// A dataset as arrays: states [n, max_len, state_dim] (padded with each trajectory's last
// state), lengths [n], succeeded [n], primitives [n, universe] (bool membership), start and
// goal [n].
absl::Status WriteDatasetNpz(const v1::Dataset& dataset, const std::string& path);

}  // namespace stitchlab::client
