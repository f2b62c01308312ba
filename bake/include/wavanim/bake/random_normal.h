// A small deterministic generator for the simulations (sensors, point clouds): SplitMix64 and a
// Box-Muller normal, so that a seed gives the same numbers on every standard
// library (std::normal_distribution's algorithm is not specified).
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

namespace wavanim {

class RandomNormal {
 public:
  explicit RandomNormal(std::uint64_t seed) : state_(seed) {}
  // A generator for one purpose of one seed: independent streams for the
  // sensors of one simulation.
  static RandomNormal Stream(std::uint64_t seed, std::uint64_t purpose, std::uint64_t index) {
    RandomNormal r(seed ^ (purpose * 0xD6E8FEB86659FD93ull) ^ (index * 0x9E3779B97F4A7C15ull));
    r.Next();
    return r;
  }
  std::uint64_t Next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double Uniform() { return static_cast<double>(Next() >> 11) * (1.0 / 9007199254740992.0); }  // [0, 1)
  double Normal() {
    const double u1 = 1.0 - Uniform();  // (0, 1]
    const double u2 = Uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  std::uint64_t state_;
};

}  // namespace wavanim
