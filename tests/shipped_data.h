#pragma once
// Where the tests find the shipped real and hardware-in-the-loop logs (../shared/data next to the
// repository; tests that need them skip with a message when it is absent) and the import maps.
#include <string>

namespace helisim::test_data {

inline std::string DataDir() { return std::string(HELISIM_SOURCE_DIR) + "/../shared/data"; }
inline std::string MapsDir() { return std::string(HELISIM_SOURCE_DIR) + "/scenarios/maps"; }

}  // namespace helisim::test_data
