#pragma once
/// \file
/// The names of the four controls as every file spells them (log.csv, models, banks, campaigns,
/// training data), in the order of dynamics::Controls: collective, lateral cyclic, longitudinal
/// cyclic, pedal.

#include <array>
#include <optional>
#include <string_view>

namespace helisim::common {

inline constexpr int kNumControls = 4;
inline constexpr std::array<const char*, kNumControls> kControlNames = {"u_col", "u_lat", "u_lon", "u_ped"};

/// Index (0 col, 1 lat, 2 lon, 3 ped) of a control name, nullopt for another name.
inline std::optional<int> ControlIndex(std::string_view name) {
  for (int i = 0; i < kNumControls; ++i)
    if (name == kControlNames[static_cast<size_t>(i)]) return i;
  return std::nullopt;
}

}  // namespace helisim::common
