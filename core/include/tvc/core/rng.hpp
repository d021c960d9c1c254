// The project's random number generator: xoshiro256++ seeded through SplitMix64.
//
// Why our own: std:: distributions are implementation-defined, so the same seed would give other
// numbers with another standard library; flights must be reproducible bit for bit everywhere.
//
// Streams: `Rng(seed, stream)` is the generator of flight `stream` of a run with `seed`. Each part
// of a flight that needs randomness (disturbance draw, turbulence, IMU, barometer) takes its own
// sub-stream with `Fork(tag)`. A sub-stream depends only on (seed, stream, tag), never on how many
// numbers the parent has drawn, so turning one part off does not shift the numbers of the others.
// A stream is identified by a 64-bit key (`key()`), which `Rng::FromKey` turns back into the same
// generator: plain data that a per-flight record can hold.
//
// Algorithms: SplitMix64 (Steele, Lea, Flood 2014) as the key mixer and seeder, xoshiro256++
// (Blackman, Vigna 2019) as the generator. Uniform doubles take the top 53 bits (exactly
// representable, in [0, 1)). Normals come from the ziggurat method (Marsaglia, Tsang 2000, in
// Doornik's 2005 form, "An improved ziggurat method to generate normal random samples"): 128
// layers of equal area v under f(x) = exp(-x^2 / 2), base layer with the tail beyond
// r = 3.442619855899; one 64-bit draw gives the layer (its low 7 bits) and the abscissa (its top
// 53 bits); 98.8 % of the draws are accepted inside a rectangle at the cost of a multiply and a
// compare; the rest go to the exact wedge test or to Marsaglia's exponential tail method. Exact
// (the rejections make the output exactly normal up to the 53-bit uniform), and deterministic:
// the layer table follows from r and v by sqrt, exp and log, computed once.
#pragma once

#include <cmath>
#include <cstdint>

namespace tvc {

// One SplitMix64 step: advances `state` and returns the next output (a bijective 64-bit mixer).
inline uint64_t SplitMix64(uint64_t& state) {
  uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// Sub-stream tags of one flight. Values are part of the reproducibility contract: never renumber.
enum class RngStream : uint64_t {
  kDisturbances = 1,
  kTurbulence = 2,
  kImu = 3,
  kBaro = 4,
  kLoopTiming = 5,
  kFaults = 12,      // faults.hpp
  kRollTorque = 13,  // the motor's roll-torque noise, per control tick (sil.cpp)
};

class Rng {
 public:
  // Flight `stream` of the run with `seed`.
  Rng(uint64_t seed, uint64_t stream) : Rng(FromKey(CombineKey(MixKey(seed), stream))) {}

  // The generator whose key is `key` (as returned by key() or ForkKey()).
  static Rng FromKey(uint64_t key) { return Rng(key, KeyTag{}); }

  uint64_t key() const { return key_; }

  // Key of the sub-stream `tag`: a function of this stream's key and the tag only.
  uint64_t ForkKey(uint64_t tag) const { return CombineKey(key_, tag); }
  Rng Fork(uint64_t tag) const { return FromKey(ForkKey(tag)); }
  Rng Fork(RngStream tag) const { return Fork(static_cast<uint64_t>(tag)); }

  // xoshiro256++.
  uint64_t NextU64() {
    const uint64_t result = Rotl(s_[0] + s_[3], 23) + s_[0];
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = Rotl(s_[3], 45);
    return result;
  }

  // Uniform on [0, 1): the top 53 bits times 2^-53.
  double Uniform() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }

  // Standard normal (ziggurat, see the banner).
  double Normal() {
    const Ziggurat& z = ZigguratTable();
    const uint64_t bits = NextU64();
    const auto layer = static_cast<unsigned>(bits & 0x7F);
    const double u = 2.0 * (static_cast<double>(bits >> 11) * 0x1.0p-53) - 1.0;
    if (std::abs(u) < z.ratio[layer]) return u * z.x[layer];
    return NormalSlow(u, layer);
  }
  double Normal(double mean, double sigma) { return mean + sigma * Normal(); }

 private:
  // Layer i spans [0, x[i]] between heights f(x[i]) and f(x[i + 1]); x[0] = v / f(r) (the base
  // layer's width with its tail folded in), x[1] = r, x[128] = 0; ratio[i] = x[i + 1] / x[i].
  struct Ziggurat {
    static constexpr int kLayers = 128;
    static constexpr double kR = 3.442619855899;
    static constexpr double kV = 9.91256303526217e-3;
    double x[kLayers + 1];
    double ratio[kLayers];
    Ziggurat();
  };
  static const Ziggurat& ZigguratTable() {
    static const Ziggurat table;
    return table;
  }
  // The draws that fall outside the layer's rectangle: the wedge under f, or the tail.
  double NormalSlow(double u, unsigned layer);

  struct KeyTag {};
  Rng(uint64_t key, KeyTag) : key_(key) {
    uint64_t sm = key;
    for (uint64_t& word : s_) word = SplitMix64(sm);
  }

  static uint64_t MixKey(uint64_t x) { return SplitMix64(x); }
  // Keys of different (parent, tag) pairs differ: the tag is mixed before it meets the parent, and
  // the result is mixed again so related parents do not give related children.
  static uint64_t CombineKey(uint64_t parent, uint64_t tag) {
    uint64_t t = tag ^ 0x6A09E667F3BCC909ULL;
    return MixKey(parent ^ SplitMix64(t));
  }
  static uint64_t Rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

  uint64_t key_ = 0;
  uint64_t s_[4] = {0, 0, 0, 0};
};

}  // namespace tvc
