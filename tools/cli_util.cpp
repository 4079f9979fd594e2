#include "tools/cli_util.h"

#include <filesystem>

#include "sim/errors.h"

namespace helisim::tools {

void PrepareOutDir(const std::string& dir, bool force) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) throw sim::OutputError(dir + ": exists and is not a directory");
    if (!fs::is_empty(dir, ec) && !force)
      throw sim::UsageError(dir + ": directory exists and is not empty (use --force to write into it)");
    if (force) {
      for (const char* f : {"log.csv", "summary.json", "events.csv", "scenario.resolved.yaml", "inputs.png",
                            "velocities.png", "attitude.png", "position.png", "sensors_imu.png", "sensors_mag.png",
                            "sensors_gps.png", "sensors_other.png", "navigation.png"})
        fs::remove(fs::path(dir) / f, ec);
      for (const auto& e : fs::directory_iterator(dir, ec)) {
        const std::string name = e.path().filename().string();
        if (name.rfind("fdi_", 0) == 0 && e.path().extension() == ".png") fs::remove(e.path(), ec);
      }
    }
  } else {
    fs::create_directories(dir, ec);
    if (ec) throw sim::OutputError(dir + ": cannot create directory: " + ec.message());
  }
}

}  // namespace helisim::tools
