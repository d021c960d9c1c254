// File helpers for the tuner: whole-file reads with a size limit, the output contract (staged
// temporary files published together), content hashes, text trimming and number formatting.
//
// The output contract: every command collects all its outputs (header, reports, CSVs) in an
// OutputFiles and publishes them at its very end. Each output goes to a temporary file
// ".<name>.tmp-<pid>-<n>" in its target's directory, is flushed to the disk (fsync) and then
// renamed over the target (rename(2) is atomic within one file system). While the temporary files
// are written and renamed, SIGINT, SIGTERM and SIGHUP (with InstallStopSignalHandlers) are
// deferred: one that arrives before the first rename cancels the publication (the temporary files
// are removed, the old outputs stay as they were) and then ends the process as it would have. A
// temporary file a SIGKILL left behind (its process is gone) is removed by the next run that writes
// the same target. "-" means standard output; a target that exists and is not a regular file (a
// FIFO, a character device such as /dev/stdout or /dev/null) is written through, never renamed
// over.
//
// Content hashes are FNV-1a 64 (Fowler, Noll, Vo; the reference offset basis 14695981039346656037
// and prime 1099511628211), written as 16 lower-case hex digits: cheap, deterministic provenance,
// not a cryptographic checksum.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace tvc::tuner {

// Size limits of the inputs (a text file past them is not what it claims to be, e.g. /dev/zero).
inline constexpr std::size_t kMaxConfigBytes = std::size_t{4} << 20;  // TOML, .eng, gains header
inline constexpr std::size_t kMaxLogBytes = std::size_t{64} << 20;    // flight logs

// The whole file as bytes, at most `max_bytes` of them. Throws std::runtime_error
// "<path>: cannot read: <reason>" or "<path>: larger than <limit> (<what>)".
std::string ReadFile(const std::filesystem::path& path, std::size_t max_bytes = kMaxConfigBytes,
                     std::string_view what = "a configuration file");

// A command's outputs, published together (see the contract above).
class OutputFiles {
 public:
  OutputFiles() = default;
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;
  ~OutputFiles();  // removes temporary files not published, delivers a deferred signal

  // Adds an output; "-" is standard output. With create_dir, missing parent directories are made
  // when staging (and removed again if the publication is cancelled). Checks the name only.
  void Add(const std::filesystem::path& path, std::string content, bool create_dir = false);
  bool ToStdout() const;  // some output is "-"
  // Adds an output written while the command runs (a long CSV kept out of memory): each Append
  // goes straight to its temporary file (or to standard output, or through to a FIFO), which
  // Stage() flushes and Publish() renames like any other. The first Append stages it (and defers
  // the stop signals, as Stage() does). Returns its index for Append.
  std::size_t AddStreamed(const std::filesystem::path& path);
  // Adds `text` to streamed output `i`. Throws std::runtime_error naming the target on failure.
  void Append(std::size_t i, std::string_view text);

  // Defers the stop signals and writes every file output to its temporary file. Throws
  // std::runtime_error naming the target on failure (everything staged so far removed).
  void Stage();
  // The temporary file output `i` (in Add order) was staged in; empty for write-through outputs.
  const std::filesystem::path& StagedPath(std::size_t i) const;
  // Renames the staged files into place, then writes the write-through outputs and standard
  // output. Returns false, publishing nothing, when `interrupted` or StopRequested() is set
  // before the first rename.
  bool Publish(const std::atomic<bool>* interrupted = nullptr);
  // Stage() then Publish().
  bool Commit(const std::atomic<bool>* interrupted = nullptr);

 private:
  struct Output {
    std::filesystem::path path;    // as given
    std::filesystem::path target;  // what is renamed over (a symlink's target)
    std::string content;
    bool create_dir = false;
    bool to_stdout = false;
    bool write_through = false;
    bool streamed = false;
    bool staged = false;
    int fd = -1;  // a streamed output's open file
    std::filesystem::path temp;
  };
  void StageOutput(Output& o);
  void Abort();
  std::vector<Output> outputs_;
  std::vector<std::filesystem::path> made_dirs_;
  bool staging_ = false;
  bool published_ = false;
};

// Handlers for SIGINT, SIGTERM and SIGHUP. Cooperative: a signal only sets StopRequested() (the
// command polls it and ends early; OutputFiles publishes nothing once it is set). Otherwise a
// signal ends the process at once, as by default, except while an OutputFiles is writing: then
// it cancels the publication and ends the process when the temporary files are gone.
void InstallStopSignalHandlers(bool cooperative);
const std::atomic<bool>& StopRequested();

// Keeps standard output for the "-" outputs: the summary text a command prints goes to standard
// error from here on, so that standard output holds the output alone.
void ReserveStdout();

// One output published at once: OutputFiles with this single file. Throws std::runtime_error
// naming the path and the reason; on failure the old file is untouched and no temporary is left.
void WriteFileAtomic(const std::filesystem::path& path, std::string_view content);

// Removes temporary files ".<name>.tmp-<pid>-<n>" of `target` whose process is gone (a SIGKILL's
// leftovers). Returns how many were removed.
int RemoveStaleTemporaries(const std::filesystem::path& target);

// `text` cut to at most `max_chars` bytes for quoting in a message ("..." marks a cut), with
// control characters shown as '?'.
std::string Excerpt(std::string_view text, std::size_t max_chars = 60);

// FNV-1a 64 of `bytes`; Fnv1a64Update continues a running hash (start from kFnvOffsetBasis).
inline constexpr std::uint64_t kFnvOffsetBasis = 14695981039346656037ULL;
std::uint64_t Fnv1a64Update(std::uint64_t hash, std::string_view bytes);
inline std::uint64_t Fnv1a64(std::string_view bytes) {
  return Fnv1a64Update(kFnvOffsetBasis, bytes);
}
std::string HexHash(std::uint64_t hash);  // 16 lower-case hex digits

// `s` without leading and trailing blanks (space, tab, CR, LF).
std::string_view Trim(std::string_view s);

// `s` in lower / upper case (ASCII letters only; other bytes as they are).
std::string Lower(std::string_view s);
std::string Upper(std::string_view s);

// The shortest decimal text that reads back as exactly `value` (std::to_chars), e.g. "0.45",
// "1e-05", "16". Non-finite values give "nan", "inf", "-inf".
std::string FormatDouble(double value);

// Parses the whole of `text` (blanks around it allowed, a leading '+' too) as a double with
// std::from_chars; false when it is not a number. "nan" and "inf" parse: callers decide whether
// they are allowed.
bool ParseDouble(std::string_view text, double& value);

}  // namespace tvc::tuner
