// The words the DEM, the pore fluid and the result writer share for a pair of particles:
// its state, how a bond broke, and the key that names the pair. One header, so that the
// DEM's `state` bytes are read by the fluid (channel_aperture.cpp) and written to results
// with one numbering.
#pragma once

#include <cstdint>
#include <utility>

namespace porodem {

// A pair in the interaction list: touching without ever having been bonded, bonded
// (intact), or a bond that broke (it keeps its U0 and acts in compression only).
enum class InteractionState : std::uint8_t { contact = 0, bonded = 1, broken = 2 };
inline constexpr std::uint8_t kContact = static_cast<std::uint8_t>(InteractionState::contact);
inline constexpr std::uint8_t kBonded = static_cast<std::uint8_t>(InteractionState::bonded);
inline constexpr std::uint8_t kBroken = static_cast<std::uint8_t>(InteractionState::broken);

// How a bond broke (A4, A6); 0 in `Interactions::broke` means it did not break this step.
enum class BreakMode : std::uint8_t { tension = 1, shear = 2 };

// The pair (a, b), either order, as one 64-bit key (hash maps of pairs).
inline std::uint64_t pair_key(std::int32_t a, std::int32_t b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

}  // namespace porodem
