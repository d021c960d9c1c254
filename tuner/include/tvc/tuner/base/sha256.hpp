// SHA-256 (FIPS 180-4) of a byte string, for the generated header's hash (formats/gains_header.hpp,
// GainsHeaderHash): the same digest as sha256sum, CMake's file(SHA256) and Python's hashlib, so
// the firmware builds compute it without the tuner.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace tvc::tuner {

std::array<std::uint8_t, 32> Sha256(std::string_view bytes);
// The digest as 64 lower-case hex digits.
std::string Sha256Hex(std::string_view bytes);

}  // namespace tvc::tuner
