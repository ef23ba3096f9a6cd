// The number of set bits in a 64-bit word, for the descriptor's and the bound's inner loops.
//
// Built for baseline x86-64 (no -mpopcnt), std::popcount is a call into libgcc per word, and
// that call was the largest item in the profile of a library's first match. The bit-parallel
// count below is a dozen inline instructions the compiler can vectorize over a loop; where the
// target has the instruction it is used.
#pragma once

#include <cstdint>

namespace a3d {

inline int bit_count(std::uint64_t x) {
#if defined(__POPCNT__)
  return __builtin_popcountll(x);
#else
  x = x - ((x >> 1) & 0x5555555555555555ull);
  x = (x & 0x3333333333333333ull) + ((x >> 2) & 0x3333333333333333ull);
  x = (x + (x >> 4)) & 0x0f0f0f0f0f0f0f0full;
  return int((x * 0x0101010101010101ull) >> 56);
#endif
}

}  // namespace a3d
