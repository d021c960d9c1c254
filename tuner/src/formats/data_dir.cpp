// FindDataDir and the default airframe and scenario paths (config_files.hpp).
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "tvc/tuner/formats/config_files.hpp"

namespace tvc::tuner {

namespace {

bool IsDataDir(const std::filesystem::path& dir) {
  std::error_code ec;
  return std::filesystem::is_regular_file(dir / "airframes" / "default.toml", ec);
}

std::filesystem::path ExecutableDir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path() : exe.parent_path();
}

}  // namespace

std::filesystem::path FindDataDir() {
  if (const char* env = std::getenv("TVC_DATA_DIR"); env != nullptr && *env != '\0') {
    if (!IsDataDir(env)) {
      throw std::runtime_error(std::string("TVC_DATA_DIR=") + env +
                               ": not a data directory (no airframes/default.toml in it)");
    }
    return env;
  }
  std::vector<std::filesystem::path> tried;
  if (const auto exe_dir = ExecutableDir(); !exe_dir.empty()) {
    for (const char* rel : {"data", "../share/tvc-tune/data", "../data", "../../data"}) {
      tried.push_back(exe_dir / rel);
    }
  }
#ifdef TVC_SOURCE_DIR
  tried.push_back(std::filesystem::path(TVC_SOURCE_DIR) / "data");
#endif
  for (const auto& dir : tried) {
    if (IsDataDir(dir)) return dir.lexically_normal();
  }
  std::string list;
  for (const auto& dir : tried) {
    list += ' ';
    list += dir.lexically_normal().string();
  }
  throw std::runtime_error("cannot find the data directory (set TVC_DATA_DIR); tried:" + list);
}

std::filesystem::path AirframePathOrDefault(const std::optional<std::filesystem::path>& given) {
  return given ? *given : FindDataDir() / "airframes" / "default.toml";
}

std::filesystem::path ScenarioPathOrDefault(const std::optional<std::filesystem::path>& given) {
  return given ? *given : FindDataDir() / "scenarios" / "default.toml";
}

}  // namespace tvc::tuner
