#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

namespace stitchlab {

// Incremental SHA-256. Not thread-safe; one instance per stream of data.
class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;

  void Update(std::string_view data);
  // Returns the lowercase hex digest. The object must not be updated afterwards.
  std::string FinishHex();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

std::string Sha256Hex(std::string_view data);

// True iff `digest` is 64 lowercase hex characters.
bool IsSha256Hex(std::string_view digest);

}  // namespace stitchlab
