#pragma once
/// @file morton.h
/// @brief Morton (Z-order) codes: three 21-bit coordinates interleaved into 63 bits, so
/// that sorting by the code keeps points near each other in space near each other in order
/// (VSA's seed order, the tets' numbering).

#include <cstdint>

namespace sealdec {

/// Spreads the low 21 bits of x to every third bit.
inline std::uint64_t spreadBits(std::uint64_t x) {
  x &= 0x1fffff;
  x = (x | x << 32) & 0x1f00000000ffffULL;
  x = (x | x << 16) & 0x1f0000ff0000ffULL;
  x = (x | x << 8) & 0x100f00f00f00f00fULL;
  x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
  x = (x | x << 2) & 0x1249249249249249ULL;
  return x;
}

/// The Morton code of three coordinates of at most 21 bits each.
inline std::uint64_t mortonCode(std::uint64_t x, std::uint64_t y, std::uint64_t z) {
  return spreadBits(x) | spreadBits(y) << 1 | spreadBits(z) << 2;
}

}  // namespace sealdec
