// Intel HEX images (the .hex scripts/teensy_build.sh writes and teensy_loader_cli flashes): the
// data records' bytes by address, and the gains header's hash the firmware build embeds in them
// (formats/gains_header.hpp, kGainsHashTag; firmware/src/gains_tag.cpp).
//
// Records ":LLAAAATT<data>CC", one a line (CR LF or LF): 00 data, 01 end of file, 02 extended
// segment address, 03 start segment address, 04 extended linear address, 05 start linear address.
// Every record's checksum is checked; a record after the end-of-file record, a missing one, two
// records writing the same byte, or anything else on a line is an error naming the file and line.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace tvc::tuner {

// Teensy 4.1's 8 MB of flash is 23 MB of HEX text; a file past this is not an image.
inline constexpr std::size_t kMaxHexBytes = std::size_t{32} << 20;

struct HexImage {
  struct Run {
    std::uint32_t address = 0;
    std::string bytes;
  };
  std::vector<Run> runs;  // contiguous bytes, by address, none touching the next
  std::size_t size() const;
};

HexImage ParseIntelHex(std::string_view text, std::string_view source);
HexImage ReadIntelHex(const std::filesystem::path& path);

// The hashes that follow kGainsHashTag in the image (kGainsHashDigits lower-case hex digits),
// distinct, in address order: one for a tvc firmware image, none for an image built before the
// tag existed or for another program.
std::vector<std::string> FindGainsHashTags(const HexImage& image);

}  // namespace tvc::tuner
