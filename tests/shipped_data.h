#pragma once
// Where the tests find the real and hardware-in-the-loop logs: the fixtures in tests/data (cut from
// the shipped logs, in every clone; tests/data/README.md) and the whole shipped logs in ../shared/data
// next to the repository (used in addition when present), and the import maps.
#include <string>

namespace helisim::test_data {

inline std::string DataDir() { return std::string(HELISIM_SOURCE_DIR) + "/../shared/data"; }
inline std::string FixtureDir() { return std::string(HELISIM_SOURCE_DIR) + "/tests/data"; }
inline std::string MapsDir() { return std::string(HELISIM_SOURCE_DIR) + "/scenarios/maps"; }

}  // namespace helisim::test_data
