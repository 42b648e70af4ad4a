// Training checkpoints: named double arrays and named texts in a small versioned binary file with a SHA-256
// trailer, published atomically. The content is produced by rl::Trainer::snapshot() (io does not know rl).
#pragma once

#include <map>
#include <string>
#include <vector>

namespace exo::io {

/// What a checkpoint holds: exact doubles (floats are stored as their exact double values) and UTF-8/binary texts.
struct CheckpointData {
  std::map<std::string, std::vector<double>> arrays;
  std::map<std::string, std::string> texts;
};

/// The file's bytes: "EXOCKPT1" magic, little-endian counts and IEEE-754 doubles, then the SHA-256 of all
/// preceding bytes (32 bytes). Deterministic: the same data gives the same bytes.
std::string encode_checkpoint(const CheckpointData& data);

/// Parses encode_checkpoint() bytes; throws InputError naming `where` on a bad magic, truncation or a hash mismatch.
CheckpointData decode_checkpoint(const std::string& bytes, const std::string& where);

/// Writes a checkpoint atomically (temp + fsync + rename): a crash leaves the previous file intact.
void save_checkpoint(const std::string& path, const CheckpointData& data);

/// Reads a checkpoint; throws InputError naming the file when it is missing or damaged.
CheckpointData load_checkpoint(const std::string& path);

}  // namespace exo::io
