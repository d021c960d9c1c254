// File helpers for the tuner: whole-file reads, atomic writes, content hashes, text trimming and
// number formatting.
//
// Every generated file (header, reports, CSVs) goes through WriteFileAtomic so that a failed or
// interrupted run never leaves a partial file: the content goes to a temporary file in the same
// directory, is flushed to the disk (fsync) and then renamed over the target (rename(2) is atomic
// within one file system). Content hashes are FNV-1a 64 (Fowler, Noll, Vo; the reference offset
// basis 14695981039346656037 and prime 1099511628211), written as 16 lower-case hex digits: cheap,
// deterministic provenance, not a cryptographic checksum.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace tvc::tuner {

// The whole file as bytes. Throws std::runtime_error("<path>: cannot read: <reason>").
std::string ReadFile(const std::filesystem::path& path);

// Replaces `path` with `content` atomically (temporary file in the same directory, fsync, rename,
// fsync of the directory). On failure the old file is untouched, the temporary file is removed
// and std::runtime_error names the path and the reason.
void WriteFileAtomic(const std::filesystem::path& path, std::string_view content);

// FNV-1a 64 of `bytes`; Fnv1a64Update continues a running hash (start from kFnvOffsetBasis).
inline constexpr std::uint64_t kFnvOffsetBasis = 14695981039346656037ULL;
std::uint64_t Fnv1a64Update(std::uint64_t hash, std::string_view bytes);
inline std::uint64_t Fnv1a64(std::string_view bytes) {
  return Fnv1a64Update(kFnvOffsetBasis, bytes);
}
std::string HexHash(std::uint64_t hash);  // 16 lower-case hex digits

// `s` without leading and trailing blanks (space, tab, CR, LF).
std::string_view Trim(std::string_view s);

// The shortest decimal text that reads back as exactly `value` (std::to_chars), e.g. "0.45",
// "1e-05", "16". Non-finite values give "nan", "inf", "-inf".
std::string FormatDouble(double value);

// Parses the whole of `text` (blanks around it allowed, a leading '+' too) as a double with
// std::from_chars; false when it is not a number. "nan" and "inf" parse: callers decide whether
// they are allowed.
bool ParseDouble(std::string_view text, double& value);

}  // namespace tvc::tuner
