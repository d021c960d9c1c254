#include "tvc/tuner/base/fs_util.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <system_error>

#include "tvc/tuner/base/distributed.hpp"

namespace tvc::tuner {

namespace {

[[noreturn]] void ThrowErrno(const std::filesystem::path& path, const char* what, int err) {
  std::string message = path.string();
  message += ": ";
  message += what;
  message += ": ";
  message += std::strerror(err);
  throw std::runtime_error(message);
}

std::string SizeText(std::size_t bytes) {
  if (bytes >= (std::size_t{1} << 30) && bytes % (std::size_t{1} << 30) == 0)
    return std::to_string(bytes >> 30) + " GiB";
  if (bytes >= (std::size_t{1} << 20) && bytes % (std::size_t{1} << 20) == 0)
    return std::to_string(bytes >> 20) + " MiB";
  return std::to_string(bytes) + " bytes";
}

// Writes all of `data` to `fd`; false with errno set on failure.
bool WriteAll(int fd, std::string_view data) {
  const char* p = data.data();
  std::size_t left = data.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  return true;
}

// Interruption (see the header): the flag, the signal that set it, whether the command polls the
// flag itself and whether outputs are being written right now.
std::atomic<bool> g_interrupted{false};
std::atomic<int> g_signal{0};
std::atomic<bool> g_cooperative{false};
std::atomic<bool> g_deferring{false};
// Where "-" outputs go: standard output, or its copy once ReserveStdout moved it aside.
int g_stdout_fd = STDOUT_FILENO;

extern "C" void OnStopSignal(int sig) {
  g_signal.store(sig);
  g_interrupted.store(true);
  if (!g_cooperative.load() && !g_deferring.load()) {
    std::signal(sig, SIG_DFL);
    std::raise(sig);
  }
}

// A signal deferred while outputs were written now ends the process as it would have.
void DeliverDeferredSignal() {
  g_deferring.store(false);
  const int sig = g_signal.load();
  if (sig != 0 && !g_cooperative.load()) {
    std::signal(sig, SIG_DFL);
    std::raise(sig);
  }
}

bool StartsWith(const std::string& s, std::string_view prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

// The pid of a temporary-file name ".<name>.tmp-<pid>-<n>" of `name`, or -1.
long TempPid(std::string_view entry, const std::string& name) {
  const std::string prefix = "." + name + ".tmp-";
  if (entry.size() <= prefix.size() || entry.substr(0, prefix.size()) != prefix) return -1;
  entry.remove_prefix(prefix.size());
  const auto dash = entry.find('-');
  if (dash == std::string_view::npos || dash == 0 || dash + 1 >= entry.size()) return -1;
  long pid = 0;
  const auto r = std::from_chars(entry.data(), entry.data() + dash, pid);
  if (r.ec != std::errc() || r.ptr != entry.data() + dash || pid <= 0) return -1;
  long attempt = 0;
  const auto r2 = std::from_chars(entry.data() + dash + 1, entry.data() + entry.size(), attempt);
  if (r2.ec != std::errc() || r2.ptr != entry.data() + entry.size()) return -1;
  return pid;
}

}  // namespace

std::string ReadFile(const std::filesystem::path& path, std::size_t max_bytes,
                     std::string_view what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw std::runtime_error(path.string() + ": cannot read: is a directory");
  }
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) ThrowErrno(path, "cannot read", errno);
  std::string out;
  struct stat st {};
  if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0) {
    if (static_cast<std::uintmax_t>(st.st_size) > max_bytes) {
      ::close(fd);
      throw std::runtime_error(path.string() + ": larger than " + SizeText(max_bytes) + " (" +
                               std::string(what) + " is not that large)");
    }
    out.reserve(static_cast<std::size_t>(st.st_size));
  }
  char buf[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      ThrowErrno(path, "cannot read", err);
    }
    if (n == 0) break;
    if (out.size() + static_cast<std::size_t>(n) > max_bytes) {
      ::close(fd);
      throw std::runtime_error(path.string() + ": larger than " + SizeText(max_bytes) + " (" +
                               std::string(what) + " is not that large)");
    }
    out.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return out;
}

int RemoveStaleTemporaries(const std::filesystem::path& target) {
  std::filesystem::path dir = target.parent_path();
  if (dir.empty()) dir = ".";
  const std::string name = target.filename().string();
  int removed = 0;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string entry = it->path().filename().string();
    const long pid = TempPid(entry, name);
    if (pid < 0) continue;
    // Alive (or not ours to judge: EPERM) -> another run is writing it.
    const bool gone = pid == static_cast<long>(::getpid()) ||
                      (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH);
    if (gone && ::unlink(it->path().c_str()) == 0) ++removed;
  }
  return removed;
}

void InstallStopSignalHandlers(bool cooperative) {
  g_cooperative.store(cooperative);
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) std::signal(sig, OnStopSignal);
}

const std::atomic<bool>& StopRequested() { return g_interrupted; }

void ReserveStdout() {
  if (g_stdout_fd != STDOUT_FILENO) return;
  std::fflush(stdout);
  const int saved = ::fcntl(STDOUT_FILENO, F_DUPFD_CLOEXEC, 3);
  if (saved < 0) return;  // no standard output to keep apart
  g_stdout_fd = saved;
  ::dup2(STDERR_FILENO, STDOUT_FILENO);
}

OutputFiles::~OutputFiles() {
  if (!published_) Abort();
  if (staging_) DeliverDeferredSignal();
}

void OutputFiles::Add(const std::filesystem::path& path, std::string content, bool create_dir) {
  Output o;
  o.path = path;
  o.content = std::move(content);
  o.create_dir = create_dir;
  if (path == "-") {
    o.to_stdout = true;
  } else if (path.empty() || !path.has_filename() || path.filename() == "." ||
             path.filename() == "..") {
    throw std::runtime_error(std::string("'").append(path.string()) +
                             "': cannot write: not a file name");
  }
  outputs_.push_back(std::move(o));
}

std::size_t OutputFiles::AddStreamed(const std::filesystem::path& path) {
  Add(path, std::string());
  outputs_.back().streamed = true;
  return outputs_.size() - 1;
}

void OutputFiles::Append(std::size_t i, std::string_view text) {
  if (!IsOutputProcess()) return;
  Output& o = outputs_.at(i);
  if (!o.streamed) throw std::logic_error("OutputFiles::Append: not a streamed output");
  if (!o.staged) {
    if (!staging_) {
      g_deferring.store(true);
      staging_ = true;
    }
    try {
      if (!o.to_stdout) StageOutput(o);
      o.staged = true;
    } catch (...) {
      Abort();
      throw;
    }
  }
  if (o.to_stdout) std::fflush(stdout);
  if (!WriteAll(o.to_stdout ? g_stdout_fd : o.fd, text)) {
    const int err = errno;
    Abort();
    ThrowErrno(o.to_stdout ? std::filesystem::path("-") : o.path, "cannot write", err);
  }
}

bool OutputFiles::ToStdout() const {
  for (const Output& o : outputs_) {
    if (o.to_stdout) return true;
  }
  return false;
}

const std::filesystem::path& OutputFiles::StagedPath(std::size_t i) const {
  return outputs_.at(i).temp;
}

void OutputFiles::Abort() {
  for (Output& o : outputs_) {
    if (o.fd >= 0) ::close(o.fd);
    o.fd = -1;
    if (!o.temp.empty()) ::unlink(o.temp.c_str());
    o.temp.clear();
  }
  for (auto it = made_dirs_.rbegin(); it != made_dirs_.rend(); ++it) ::rmdir(it->c_str());
  made_dirs_.clear();
}

void OutputFiles::StageOutput(Output& o) {
  std::filesystem::path dir = o.path.parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  if (o.create_dir && !std::filesystem::exists(dir, ec)) {
    // Made one level at a time so that a cancelled publication removes exactly these.
    std::vector<std::filesystem::path> missing;
    for (std::filesystem::path d = dir; !d.empty() && !std::filesystem::exists(d, ec);
         d = d.parent_path()) {
      missing.push_back(d);
      if (d == d.parent_path()) break;
    }
    for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
      if (::mkdir(it->c_str(), 0755) != 0 && errno != EEXIST)
        ThrowErrno(o.path, "cannot create the directory", errno);
      made_dirs_.push_back(*it);
    }
  }
  if (!std::filesystem::is_directory(dir, ec)) {
    throw std::runtime_error(o.path.string() + ": cannot write: directory " + dir.string() +
                             " does not exist");
  }
  // What the path names now: nothing or a regular file (replaced atomically), a symlink
  // (its target is replaced, the link kept), anything else (written through).
  o.target = o.path;
  struct stat lst {};
  if (::lstat(o.path.c_str(), &lst) == 0) {
    if (S_ISLNK(lst.st_mode)) {
      struct stat st {};
      char* resolved = ::realpath(o.path.c_str(), nullptr);
      const std::string real = resolved ? resolved : "";
      std::free(resolved);
      if (real.empty()) {
        // Dangling, or a descriptor link such as /dev/stdout -> /proc/self/fd/1 -> pipe:[..].
        o.write_through = ::stat(o.path.c_str(), &st) == 0;
      } else if (StartsWith(real, "/proc/") || StartsWith(real, "/dev/") ||
                 ::stat(real.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) {
        o.write_through = !(::stat(real.c_str(), &st) == 0 && S_ISDIR(st.st_mode));
        if (!o.write_through)
          throw std::runtime_error(o.path.string() + ": cannot write: is a directory");
      } else {
        o.target = real;
      }
    } else if (S_ISDIR(lst.st_mode)) {
      throw std::runtime_error(o.path.string() + ": cannot write: is a directory");
    } else if (!S_ISREG(lst.st_mode)) {
      o.write_through = true;
    }
  }
  if (o.write_through) {
    if (o.streamed) {
      o.fd = ::open(o.path.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
      if (o.fd < 0) ThrowErrno(o.path, "cannot write", errno);
    }
    return;
  }
  RemoveStaleTemporaries(o.target);
  std::filesystem::path tdir = o.target.parent_path();
  if (tdir.empty()) tdir = ".";
  // O_EXCL on a name unique to this process and attempt: no other writer shares the file.
  int fd = -1;
  for (int attempt = 0; attempt < 1000 && fd < 0; ++attempt) {
    std::string name = ".";
    name += o.target.filename().string();
    name += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(attempt);
    const std::filesystem::path tmp = tdir / name;
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd >= 0) {
      o.temp = tmp;
    } else if (errno != EEXIST) {
      ThrowErrno(o.path, "cannot create a temporary file", errno);
    }
  }
  if (fd < 0) ThrowErrno(o.path, "cannot create a temporary file", EEXIST);
  // A replaced file keeps its permission bits.
  struct stat old {};
  if (::stat(o.target.c_str(), &old) == 0 && S_ISREG(old.st_mode))
    ::fchmod(fd, old.st_mode & 07777);
  if (o.streamed) {
    o.fd = fd;  // written by Append, flushed by Stage()
    return;
  }
  const bool written = WriteAll(fd, o.content);
  const int write_err = errno;
  if (!written) {
    ::close(fd);
    ThrowErrno(o.path, "cannot write", write_err);
  }
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    ThrowErrno(o.path, "cannot flush to disk", err);
  }
  if (::close(fd) != 0) ThrowErrno(o.path, "cannot close", errno);
}

void OutputFiles::Stage() {
  // Under MPI every process computes the same outputs; process 0 alone writes them.
  if (!IsOutputProcess()) return;
  if (!staging_) {
    g_deferring.store(true);
    staging_ = true;
  }
  try {
    for (Output& o : outputs_) {
      if (!o.staged && !o.to_stdout) StageOutput(o);
      o.staged = true;
      if (o.fd < 0) continue;
      // A streamed output is complete: flush it to the disk like the others.
      const int fd = o.fd;
      o.fd = -1;
      if (!o.write_through && ::fsync(fd) != 0) {
        const int err = errno;
        ::close(fd);
        ThrowErrno(o.path, "cannot flush to disk", err);
      }
      if (::close(fd) != 0) ThrowErrno(o.path, "cannot close", errno);
    }
  } catch (...) {
    Abort();
    throw;
  }
}

bool OutputFiles::Publish(const std::atomic<bool>* interrupted) {
  if (!IsOutputProcess()) {
    published_ = true;
    return !((interrupted != nullptr && interrupted->load()) || g_interrupted.load());
  }
  if (!staging_) Stage();
  if ((interrupted != nullptr && interrupted->load()) || g_interrupted.load()) {
    Abort();
    return false;
  }
  // The commit point: from the first rename on, the run's outputs are the new ones.
  std::vector<std::filesystem::path> dirs;
  for (Output& o : outputs_) {
    if (o.temp.empty()) continue;
    if (std::rename(o.temp.c_str(), o.target.c_str()) != 0) {
      const int err = errno;
      if (!published_) made_dirs_.clear();  // keep directories that hold published files
      Abort();
      ThrowErrno(o.path, "cannot rename into place", err);
    }
    published_ = true;
    o.temp.clear();
    std::filesystem::path d = o.target.parent_path();
    if (d.empty()) d = ".";
    if (std::find(dirs.begin(), dirs.end(), d) == dirs.end()) dirs.push_back(d);
  }
  // Persist the renames; a failure here leaves complete files either way, so it is ignored.
  for (const auto& d : dirs) {
    const int dir_fd = ::open(d.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dir_fd >= 0) {
      ::fsync(dir_fd);
      ::close(dir_fd);
    }
  }
  for (const Output& o : outputs_) {
    if (o.streamed) continue;  // written as the command ran
    if (o.to_stdout) {
      std::fflush(stdout);
      if (!WriteAll(g_stdout_fd, o.content))
        ThrowErrno("-", "cannot write to standard output", errno);
    } else if (o.write_through) {
      const int fd = ::open(o.path.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
      if (fd < 0) ThrowErrno(o.path, "cannot write", errno);
      const bool ok = WriteAll(fd, o.content);
      const int err = errno;
      ::close(fd);
      if (!ok) ThrowErrno(o.path, "cannot write", err);
    }
  }
  published_ = true;
  made_dirs_.clear();
  return true;
}

bool OutputFiles::Commit(const std::atomic<bool>* interrupted) {
  Stage();
  return Publish(interrupted);
}

void WriteFileAtomic(const std::filesystem::path& path, std::string_view content) {
  OutputFiles out;
  out.Add(path, std::string(content));
  out.Commit();
}

std::string Excerpt(std::string_view text, std::size_t max_chars) {
  std::string out;
  const bool cut = text.size() > max_chars;
  if (cut) text = text.substr(0, max_chars);
  out.reserve(text.size() + 3);
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    out += (u < 0x20 || u == 0x7f) ? '?' : c;
  }
  if (cut) out += "...";
  return out;
}

std::uint64_t Fnv1a64Update(std::uint64_t hash, std::string_view bytes) {
  constexpr std::uint64_t kPrime = 1099511628211ULL;
  for (const char c : bytes) {
    hash ^= static_cast<unsigned char>(c);
    hash *= kPrime;
  }
  return hash;
}

std::string HexHash(std::uint64_t hash) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(hash));
  return buf;
}

std::string_view Trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::string Lower(std::string_view s) {
  std::string out(s);
  for (auto& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string Upper(std::string_view s) {
  std::string out(s);
  for (auto& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

std::string FormatDouble(double value) {
  char buf[64];
  const auto result = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, result.ptr);
}

bool ParseDouble(std::string_view text, double& value) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t' || text.back() == '\r')) {
    text.remove_suffix(1);
  }
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty()) return false;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  return result.ec == std::errc() && result.ptr == text.data() + text.size();
}

}  // namespace tvc::tuner
