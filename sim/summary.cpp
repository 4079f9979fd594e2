#include "sim/summary.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "sim/errors.h"
#include "sim/fdi_outcome.h"
#include "sim/yaml_doc.h"

namespace helisim::sim {

std::string JsonString(const std::string& s) {
  std::string o = "\"";
  for (unsigned char c : s) {
    switch (c) {
      case '"': o += "\\\""; break;
      case '\\': o += "\\\\"; break;
      case '\n': o += "\\n"; break;
      case '\t': o += "\\t"; break;
      case '\r': o += "\\r"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof(buf), "\\u%04x", c);
          o += buf;
        } else {
          o += static_cast<char>(c);
        }
    }
  }
  return o + "\"";
}

namespace {
std::string Num(double v) { return std::isfinite(v) ? FormatDouble(v) : "null"; }
}  // namespace

std::string SummaryJson(const Scenario& s, const RunResult& r, const std::string& version) {
  std::ostringstream o;
  const auto& t = r.trim;
  o << "{\n";
  o << "  \"format_version\": " << kSummaryFormatVersion << ",\n";
  o << "  \"helisim_version\": " << JsonString(version) << ",\n";
  o << "  \"scenario\": " << JsonString(s.file) << ",\n";
  o << "  \"name\": " << JsonString(s.name) << ",\n";
  o << "  \"seed\": " << s.seed << ",\n";
  o << "  \"status\": " << JsonString(RunStatusName(r.status)) << ",\n";
  o << "  \"status_time_s\": " << Num(r.status_time) << ",\n";
  o << "  \"status_reason\": " << JsonString(r.status_reason) << ",\n";
  o << "  \"duration_s\": " << Num(r.duration_flown) << ",\n";
  o << "  \"control_rate_hz\": " << Num(s.control_rate) << ",\n";
  o << "  \"ticks\": " << r.ticks << ",\n";
  o << "  \"wall_s\": " << Num(r.wall_s) << ",\n";
  o << "  \"real_time_factor\": " << Num(r.real_time_factor()) << ",\n";
  o << "  \"integrator\": {\"method\": " << JsonString(IntegratorMethodName(s.integrator.method))
    << ", \"rtol\": " << Num(s.integrator.rtol) << ", \"atol\": " << Num(s.integrator.atol)
    << ", \"steps\": " << r.integrator.steps << ", \"rhs_evals\": " << r.integrator.rhs_evals
    << ", \"error_test_failures\": " << r.integrator.error_test_failures
    << ", \"restarts\": " << r.integrator.restarts << "},\n";
  o << "  \"trim\": {\"u_col\": " << Num(t.u.col) << ", \"u_lat\": " << Num(t.u.lat) << ", \"u_lon\": " << Num(t.u.lon)
    << ", \"u_ped\": " << Num(t.u.ped) << ", \"thrust_n\": " << Num(t.aux.thrust_mr)
    << ", \"torque_nm\": " << Num(t.aux.torque_mr) << ", \"induced_velocity_mps\": " << Num(t.aux.induced_velocity)
    << ", \"max_residual\": " << Num(t.max_residual) << "},\n";
  o << "  \"navigation\": {\"source\": " << JsonString(s.nav_from_truth ? "truth" : "filter")
    << ", \"updates_accepted_of_received\": " << JsonString(r.nav_stats) << "},\n";
  int n_faults = 0;
  for (const auto& e : r.events) n_faults += e.kind == "fault_onset";
  o << "  \"fault_onsets\": " << n_faults << ",\n";
  if (r.fdi) {
    o << "  \"fdi\": {\"bank\": " << JsonString(s.fdi.bank_file) << ", \"structure\": "
      << JsonString(fdi::BankStructureName(s.fdi.monitor.structure)) << ", \"detector\": "
      << JsonString(fdi::DetectorTypeName(s.fdi.monitor.detector.type)) << ", \"thresholds\": "
      << JsonString(s.fdi.thresholds_file) << ", \"reconfiguration\": " << (s.fdi.reconfigure ? "true" : "false") << "},\n";
    o << FdiOutcomeJson(r.faults, r.false_alarms) << ",\n";
  }
  o << "  \"controller\": {\"closed_loop_spectral_radius\": " << Num(r.controller_spectral_radius)
    << ", \"closed_loop_min_damping\": " << Num(r.controller_min_damping) << "}\n";
  o << "}\n";
  return o.str();
}

namespace {
std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}
}  // namespace

std::string EventsCsv(const RunResult& r) {
  std::string o = "t,kind,channel,detail\n";
  for (const auto& e : r.events)
    o += FormatDouble(e.t) + "," + CsvField(e.kind) + "," + CsvField(e.channel) + "," + CsvField(e.detail) + "\n";
  return o;
}

void WriteFileAtomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw OutputError(path + ": cannot open for writing");
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  if (std::fclose(f) != 0 || !ok) throw OutputError(path + ": write failed");
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw OutputError(path + ": cannot rename " + tmp);
}

}  // namespace helisim::sim
