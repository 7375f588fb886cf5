// libFuzzer target: blob reassembly. The input describes an upload as pieces of any sizes
// (scaled up so that blobs span several 1 MiB chunks) and what to do with it: declare the right
// digest or a wrong one, and corrupt a stored chunk or not. Invariants checked on every input:
// a wrong digest stores nothing; a right one reads back byte for byte, chunk by chunk, with the
// stated size and chunk count; a corrupted chunk is reported as DATA_LOSS, never returned.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "common/sha256.h"
#include "storage/blob_store.h"
#include "storage/database.h"

namespace {

using stitchlab::storage::BlobStore;
using stitchlab::storage::Database;

void Check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "invariant broken: %s\n", what);
    std::abort();
  }
}

Database& Db() {
  static Database* db = [] {
    auto opened = Database::Open(":memory:");
    Check(opened.ok(), "open");
    return opened->release();
  }();
  return *db;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const uint8_t flags = data[0];
  const bool wrong_digest = flags & 1;
  const bool corrupt = flags & 2;
  constexpr size_t kMaxTotal = size_t{3} << 20;
  std::vector<std::string> pieces;
  std::string whole;
  for (size_t i = 1; i + 1 < size && whole.size() < kMaxTotal; i += 2) {
    // Scale: a 2-byte descriptor covers 0 .. 65535 * 53 bytes; small values stay small.
    size_t length = (static_cast<size_t>(data[i]) | static_cast<size_t>(data[i + 1]) << 8);
    if (flags & 4) length *= 53;
    length = std::min(length, kMaxTotal - whole.size());
    std::string piece(length, '\0');
    for (size_t k = 0; k < length; ++k) piece[k] = static_cast<char>((k * 131 + i) >> 3);
    whole += piece;
    pieces.push_back(std::move(piece));
  }
  const std::string digest = stitchlab::Sha256Hex(whole);
  const std::string declared = wrong_digest ? stitchlab::Sha256Hex(whole + "x") : digest;
  Database& db = Db();
  BlobStore blobs(&db);
  auto put = db.Transaction([&] { return blobs.Put(pieces, declared, 0); });
  if (wrong_digest) {
    Check(!put.ok(), "a wrong digest was accepted");
    auto info = db.Read([&] { return blobs.Info(declared); });
    Check(info.ok() && !info->has_value(), "a refused blob left a row");
  } else {
    Check(put.ok(), "a correct upload was refused");
    Check(put->digest == digest, "digest");
    auto info = db.Read([&] { return blobs.Info(digest); });
    Check(info.ok() && info->has_value(), "info");
    const int64_t chunk = stitchlab::storage::kBlobChunkBytes;
    Check((*info)->size == static_cast<int64_t>(whole.size()), "size");
    Check((*info)->chunks == (static_cast<int64_t>(whole.size()) + chunk - 1) / chunk, "chunks");
    for (int64_t c = 0; c < (*info)->chunks; ++c) {
      auto part = db.Read([&] { return blobs.ReadChunk(digest, c); });
      Check(part.ok() && *part == whole.substr(c * chunk, chunk), "chunk content");
    }
    if (corrupt && !whole.empty()) {
      auto s = db.Transaction([&]() -> absl::Status {
        auto q = db.Prepare(
            "UPDATE blob_chunks SET data = CAST(? AS BLOB) || substr(data, 2) "
            "WHERE digest = ? AND idx = 0");
        q.BindBlob(1, std::string(1, static_cast<char>(whole[0] ^ 0x5a))).Bind(2, digest);
        return q.Run();
      });
      Check(s.ok(), "corrupt");
      auto all = db.Read([&] { return blobs.ReadAll(digest); });
      Check(!all.ok() && absl::IsDataLoss(all.status()), "a corrupted chunk was returned");
    } else {
      auto all = db.Read([&] { return blobs.ReadAll(digest); });
      Check(all.ok() && *all == whole, "reassembled content");
    }
  }
  // Leave the store empty for the next input.
  auto cleared = db.Transaction([&]() -> absl::Status {
    auto chunks = db.Prepare("DELETE FROM blob_chunks");
    if (absl::Status s = chunks.Run(); !s.ok()) return s;
    return db.Prepare("DELETE FROM blobs").Run();
  });
  Check(cleared.ok(), "clear");
  return 0;
}
