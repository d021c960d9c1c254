#include "tvc/tuner/campaign/pil.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "tvc/fw/pil_frame.hpp"

extern char** environ;

namespace tvc::tuner {
namespace {

void ReadAll(int fd, uint8_t* buf, size_t n, const char* what) {
  while (n > 0) {
    const ssize_t got = read(fd, buf, n);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0)
      throw std::runtime_error(std::string("PIL: the target stopped answering (") + what + ")");
    buf += got;
    n -= static_cast<size_t>(got);
  }
}

void WriteAll(int fd, const uint8_t* buf, size_t n) {
  while (n > 0) {
    const ssize_t put = write(fd, buf, n);
    if (put < 0 && errno == EINTR) continue;
    if (put <= 0) throw std::runtime_error("PIL: cannot write to the target");
    buf += put;
    n -= static_cast<size_t>(put);
  }
}

}  // namespace

PilTarget::PilTarget(const std::string& elf_path, const std::string& qemu) {
  if (!std::filesystem::is_regular_file(elf_path))
    throw std::runtime_error(elf_path + ": no such PIL image (scripts/ci_pil.sh builds it)");
  char tmpl[] = "/tmp/tvc-pil.XXXXXX";
  if (mkdtemp(tmpl) == nullptr) throw std::runtime_error("PIL: cannot make a temporary folder");
  dir_ = tmpl;
  const std::string in = dir_ + "/in", out = dir_ + "/out";
  if (mkfifo(in.c_str(), 0600) != 0 || mkfifo(out.c_str(), 0600) != 0)
    throw std::runtime_error("PIL: cannot make the FIFOs in " + dir_);
  const std::string append = in + " " + out;
  std::vector<std::string> args = {qemu,
                                   "-M",
                                   "mps2-an500",
                                   "-cpu",
                                   "cortex-m7",
                                   "-display",
                                   "none",
                                   "-monitor",
                                   "none",
                                   "-serial",
                                   "none",
                                   "-semihosting-config",
                                   "enable=on,target=native",
                                   "-icount",
                                   "shift=0",
                                   "-kernel",
                                   elf_path,
                                   "-append",
                                   append};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawnp(&pid, qemu.c_str(), nullptr, nullptr, argv.data(), environ) != 0)
    throw std::runtime_error("PIL: cannot start " + qemu + " (scripts/setup.sh installs it)");
  pid_ = pid;
  // The same order as the image: its output first, then its input.
  from_target_ = open(out.c_str(), O_RDONLY);
  to_target_ = open(in.c_str(), O_WRONLY);
  if (from_target_ < 0 || to_target_ < 0) throw std::runtime_error("PIL: cannot open the FIFOs");
  uint8_t hello[fw::kPilHelloBytes];
  ReadAll(from_target_, hello, sizeof(hello), "hello");
  if (hello[0] != 'H') throw std::runtime_error("PIL: the target's first frame is not a hello");
  const uint8_t* p = hello + 1;
  mvfr0_ = fw::pil_detail::GetU32(p);
  const uint32_t counts = fw::pil_detail::GetU32(p);
  if (counts == 0) throw std::runtime_error("PIL: SysTick does not count");
  instructions_per_count_ = static_cast<double>(1u << 21) / static_cast<double>(counts);
}

fw::Outputs PilTarget::Update(const fw::Inputs& in, fw::PilInternals* internals) {
  uint8_t frame[fw::kPilInputBytes];
  fw::PackPilInputs(in, frame);
  WriteAll(to_target_, frame, sizeof(frame));
  uint8_t reply[fw::kPilOutputBytes];
  ReadAll(from_target_, reply, sizeof(reply), "outputs");
  fw::Outputs out{};
  uint32_t counts = 0;
  fw::PilInternals k{};
  if (!fw::UnpackPilOutputs(reply, &out, &counts, &k))
    throw std::runtime_error("PIL: a malformed output frame");
  instructions_.push_back(static_cast<double>(counts) * instructions_per_count_);
  if (internals) *internals = k;
  return out;
}

void PilTarget::Finish() {
  if (to_target_ >= 0) {
    uint8_t end[fw::kPilInputBytes];
    std::memset(end, 'E', sizeof(end));
    try {
      WriteAll(to_target_, end, sizeof(end));
    } catch (const std::runtime_error&) {
    }
    close(to_target_);
    to_target_ = -1;
  }
  if (from_target_ >= 0) {
    close(from_target_);
    from_target_ = -1;
  }
  if (pid_ > 0) {
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
  }
  if (!dir_.empty()) {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
    dir_.clear();
  }
}

PilTarget::~PilTarget() {
  if (pid_ > 0 && to_target_ < 0) kill(pid_, SIGTERM);
  Finish();
}

}  // namespace tvc::tuner
