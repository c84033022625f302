#pragma once
/// @file Seeded random numbers of the simulator: every random quantity of a run comes from one
/// RandomStream, so the same seed gives the same run on every machine with IEEE doubles (the
/// normal deviates are computed here, not by std::normal_distribution, whose algorithm is
/// implementation-defined).
#include <cmath>
#include <cstdint>
#include <random>

namespace maglev::sim {

/// SplitMix64 (Steele, Lea, Flood, "Fast splittable pseudorandom number generators", OOPSLA 2014):
/// a bijective mixer that turns related seeds (a master seed plus a run index) into independent
/// ones.
constexpr std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

/// The seed of stream `index` derived from `master`.
constexpr std::uint64_t derive_seed(std::uint64_t master, std::uint64_t index) {
  return splitmix64(master ^ splitmix64(index + 0x632BE59BD9B4E019ULL));
}

/// mt19937_64 with standard normal deviates by Marsaglia's polar method (Marsaglia & Bray, SIAM
/// Review 6(3), 1964), which yields deviates in pairs; the spare is kept. No allocation.
class RandomStream {
 public:
  explicit RandomStream(std::uint64_t seed = 0) : engine_(seed) {}

  void reseed(std::uint64_t seed) {
    engine_.seed(seed);
    has_spare_ = false;
  }

  /// Uniform on (-1, 1) with 53 random bits.
  double uniform_pm1() noexcept {
    return static_cast<double>(static_cast<std::int64_t>(engine_() >> 10) - (1LL << 53)) *
           (1.0 / 9007199254740992.0);
  }

  /// A standard normal deviate.
  double normal() noexcept {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u, v, s;
    do {
      u = uniform_pm1();
      v = uniform_pm1();
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double f = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * f;
    has_spare_ = true;
    return u * f;
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace maglev::sim
