// Intel HEX reading and the header hash's tag; see intel_hex.hpp.
#include "tvc/tuner/formats/intel_hex.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/formats/gains_header.hpp"

namespace tvc::tuner {

namespace {

int HexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool IsLowerHex(char c) { return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'); }

}  // namespace

std::size_t HexImage::size() const {
  std::size_t n = 0;
  for (const Run& r : runs) n += r.bytes.size();
  return n;
}

HexImage ParseIntelHex(std::string_view text, std::string_view source) {
  const std::string src(source);
  std::size_t line_no = 0;
  const auto fail = [&](const std::string& what) {
    throw std::runtime_error(src + ":" + std::to_string(line_no) + ": " + what);
  };
  std::vector<HexImage::Run> records;
  std::uint32_t base = 0;  // from the extended address records
  bool ended = false;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    start = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty()) continue;
    if (ended) fail("a record after the end-of-file record");
    if (line.front() != ':') fail("not an Intel HEX record (no ':'): " + Excerpt(line));
    const std::string_view digits = line.substr(1);
    if (digits.size() < 10 || digits.size() % 2 != 0)
      fail("a record of " + std::to_string(digits.size()) + " hex digits: " + Excerpt(line));
    std::string bytes;
    for (std::size_t i = 0; i < digits.size(); i += 2) {
      const int hi = HexDigit(digits[i]), lo = HexDigit(digits[i + 1]);
      if (hi < 0 || lo < 0) fail("not a hex digit in " + Excerpt(line));
      bytes += static_cast<char>(hi * 16 + lo);
    }
    const auto byte = [&](std::size_t i) { return static_cast<std::uint8_t>(bytes[i]); };
    const std::size_t count = byte(0);
    if (bytes.size() != count + 5)
      fail("the record says " + std::to_string(count) + " data bytes and holds " +
           std::to_string(bytes.size() - 5));
    unsigned sum = 0;
    for (std::size_t i = 0; i < bytes.size(); ++i) sum += byte(i);
    if (sum % 256 != 0) fail("checksum mismatch: " + Excerpt(line));
    const std::uint32_t offset = (std::uint32_t{byte(1)} << 8) | byte(2);
    const int type = byte(3);
    const std::string data = bytes.substr(4, count);
    switch (type) {
      case 0:
        if (std::uint64_t{base} + offset + count > (std::uint64_t{1} << 32))
          fail("data past the 4 GiB address space");
        if (count > 0) records.push_back({base + offset, data});
        break;
      case 1:
        ended = true;
        break;
      case 2:
      case 4:
        if (count != 2) fail("an extended address record needs 2 data bytes");
        base = ((std::uint32_t{byte(4)} << 8) | byte(5)) << (type == 2 ? 4 : 16);
        break;
      case 3:
      case 5:
        if (count != 4) fail("a start address record needs 4 data bytes");
        break;
      default:
        fail("unknown record type " + std::to_string(type));
    }
  }
  if (!ended) {
    line_no = std::max<std::size_t>(line_no, 1);
    fail("no end-of-file record (a cut image?)");
  }
  std::stable_sort(
      records.begin(), records.end(),
      [](const HexImage::Run& a, const HexImage::Run& b) { return a.address < b.address; });
  HexImage image;
  for (HexImage::Run& r : records) {
    if (!image.runs.empty()) {
      HexImage::Run& last = image.runs.back();
      const std::uint64_t last_end = std::uint64_t{last.address} + last.bytes.size();
      if (r.address < last_end) {
        throw std::runtime_error(
            fmt::format("{}: two records write the byte at {:#010x}", src, r.address));
      }
      if (r.address == last_end) {
        last.bytes += r.bytes;
        continue;
      }
    }
    image.runs.push_back(std::move(r));
  }
  return image;
}

HexImage ReadIntelHex(const std::filesystem::path& path) {
  return ParseIntelHex(ReadFile(path, kMaxHexBytes, "an Intel HEX image"), path.string());
}

std::vector<std::string> FindGainsHashTags(const HexImage& image) {
  std::vector<std::string> out;
  for (const HexImage::Run& r : image.runs) {
    for (std::size_t at = r.bytes.find(kGainsHashTag); at != std::string::npos;
         at = r.bytes.find(kGainsHashTag, at + 1)) {
      const std::size_t from = at + kGainsHashTag.size();
      if (from + kGainsHashDigits > r.bytes.size()) break;
      const std::string hash = r.bytes.substr(from, kGainsHashDigits);
      if (!std::all_of(hash.begin(), hash.end(), IsLowerHex)) continue;
      if (std::find(out.begin(), out.end(), hash) == out.end()) out.push_back(hash);
    }
  }
  return out;
}

}  // namespace tvc::tuner
