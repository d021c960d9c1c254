// Shared by the libFuzzer harnesses: a scratch directory for parsers that read files (the airframe
// and scenario loaders resolve the motor file relative to the airframe's own directory), and the
// rule every harness follows: a std::runtime_error is the parser's answer to bad input (fine);
// anything else (another exception, a crash, a sanitizer report, a hang) is a finding.
#pragma once

#include <stdlib.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace tvc::fuzz {

// <tmp>/tvc_fuzz_<pid>/ with airframes/ (the input goes there) and motors -> the data's motors, so
// that the seeds' "../motors/AeroTech_I59WN-P.eng" resolves.
inline const std::filesystem::path& ScratchDir() {
  static const std::filesystem::path dir = [] {
    const char* base = std::getenv("TMPDIR");
    std::filesystem::path d = std::filesystem::path(base && *base ? base : "/tmp") /
                              ("tvc_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d / "airframes");
    std::error_code ec;
    std::filesystem::create_directory_symlink(std::filesystem::path(TVC_DATA_DIR) / "motors",
                                              d / "motors", ec);
    std::atexit([] {
      std::error_code e;
      std::filesystem::remove_all(ScratchDir(), e);
    });
    return d;
  }();
  return dir;
}

// Writes `bytes` to <scratch>/airframes/<name> and returns the path.
inline std::filesystem::path WriteInput(const std::string& name, std::string_view bytes) {
  const std::filesystem::path p = ScratchDir() / "airframes" / name;
  std::ofstream(p, std::ios::binary | std::ios::trunc)
      .write(bytes.data(), static_cast<long>(bytes.size()));
  return p;
}

inline std::string_view AsText(const uint8_t* data, size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace tvc::fuzz
