#pragma once
/// \file
/// The FDI test scenario shared by the loop's FDI tests (tests/sim) and the replay tests
/// (tests/campaign): a 60 s hover with one 3211 per channel, the shipped OKID bank and thresholds.

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "sim/scenario.h"

namespace helisim::sim::test_util {

inline const std::string kSrc = HELISIM_SOURCE_DIR;
inline std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("helisim_fdi_loop_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

/// 60 s hover with one 3211 per channel (the pedal one at 40-42.8 s), moderate turbulence.
inline std::string ScenarioText(const std::string& faults, uint64_t seed, const std::string& extra_fdi = "",
                                const std::string& nav = "truth", const std::string& lat_amplitude = "0.004",
                                double lat_start = 20) {
  char lat[160];
  std::snprintf(lat, sizeof(lat), "  - {type: \"3211\", channel: lat, start: %g, amplitude: %s, unit_time: 0.3}\n",
                lat_start, lat_amplitude.c_str());
  return "format_version: 1\nduration: 60\nseed: " + std::to_string(seed) + "\nvehicle: " + kSrc +
         "/scenarios/vehicles/xcell60.yaml\n"
         "wind: {mean_speed: 3.0, mean_direction: 4.71238898, turbulence_enabled: 1, w20: 15.433}\n"
         "manoeuvres:\n"
         "  - {type: \"3211\", channel: col, start: 10, amplitude: 0.010, unit_time: 0.5}\n" +
         std::string(lat) +
         "  - {type: \"3211\", channel: lon, start: 30, amplitude: 0.004, unit_time: 0.3}\n"
         "  - {type: \"3211\", channel: ped, start: 40, amplitude: 0.030, unit_time: 0.4}\n"
         "navigation: {source: " +
         nav + "}\n" + (faults.empty() ? "" : "faults:\n" + faults) + "fdi:\n  bank: " + kSrc +
         "/scenarios/banks/okid.yaml\n  thresholds: " + kSrc +
         "/scenarios/banks/okid.thresholds.yaml\n  collapse_window: 1.0\n" + extra_fdi;
}

inline Scenario Load(const std::string& text, const std::string& name) {
  const std::string path = TempPath(name + ".yaml");
  std::ofstream(path) << text;
  return LoadScenario(path);
}

}  // namespace helisim::sim::test_util
