// The hash of the tvc_gains.h this image was compiled with, tagged so that tvc-tune preflight
// finds it in the image: "TVCHDR:" and the first 16 hex digits of the SHA-256 of the header
// file's bytes (docs/FORMATS.md, "The header's hash"). Every build computes it of the header it
// compiles and passes it as TVC_GAINS_HASH: firmware/CMakeLists.txt (host),
// firmware/cross/firmware_m7.cmake (Cortex-M7 images), scripts/teensy_build.sh and
// firmware/teensy/gains_hash.py (PlatformIO). DefaultConfig reads the hash from here.
#include "tvc/fw/config.hpp"

#ifndef TVC_GAINS_HASH
#error "TVC_GAINS_HASH: the build must pass the hash of the tvc_gains.h it compiles"
#endif

namespace tvc::fw {

const char kGainsHeaderTag[] = "TVCHDR:" TVC_GAINS_HASH;

static_assert(sizeof("TVCHDR:" TVC_GAINS_HASH) == kGainsHeaderTagPrefix + kHeaderHashCapacity,
              "TVC_GAINS_HASH must be 16 hex digits");

}  // namespace tvc::fw
