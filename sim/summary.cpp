#include "sim/summary.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "common/csv.h"
#include "common/file.h"
#include "common/format.h"
#include "common/yaml.h"
#include "sim/errors.h"
#include "sim/fdi_outcome.h"

namespace helisim::sim {

namespace {
std::string Num(double v) { return common::FormatJsonNumber(v); }
}  // namespace

std::string SummaryJson(const Scenario& s, const RunResult& r, const std::string& version) {
  std::ostringstream o;
  const auto& t = r.trim;
  o << "{\n";
  o << "  \"format_version\": " << kSummaryFormatVersion << ",\n";
  o << "  \"helisim_version\": " << common::JsonString(version) << ",\n";
  o << "  \"scenario\": " << common::JsonString(s.file) << ",\n";
  o << "  \"name\": " << common::JsonString(s.name) << ",\n";
  o << "  \"seed\": " << s.seed << ",\n";
  o << "  \"status\": " << common::JsonString(RunStatusName(r.status)) << ",\n";
  o << "  \"status_time_s\": " << Num(r.status_time) << ",\n";
  o << "  \"status_reason\": " << common::JsonString(r.status_reason) << ",\n";
  o << "  \"duration_s\": " << Num(r.duration_flown) << ",\n";
  o << "  \"control_rate_hz\": " << Num(s.control_rate) << ",\n";
  o << "  \"ticks\": " << r.ticks << ",\n";
  o << "  \"wall_s\": " << Num(r.wall_s) << ",\n";
  o << "  \"real_time_factor\": " << Num(r.real_time_factor()) << ",\n";
  o << "  \"integrator\": {\"method\": " << common::JsonString(IntegratorMethodName(s.integrator.method))
    << ", \"rtol\": " << Num(s.integrator.rtol) << ", \"atol\": " << Num(s.integrator.atol)
    << ", \"steps\": " << r.integrator.steps << ", \"rhs_evals\": " << r.integrator.rhs_evals
    << ", \"error_test_failures\": " << r.integrator.error_test_failures << ", \"restarts\": " << r.integrator.restarts
    << "},\n";
  o << "  \"trim\": {\"u_col\": " << Num(t.u.col) << ", \"u_lat\": " << Num(t.u.lat) << ", \"u_lon\": " << Num(t.u.lon)
    << ", \"u_ped\": " << Num(t.u.ped) << ", \"thrust_n\": " << Num(t.aux.thrust_mr)
    << ", \"torque_nm\": " << Num(t.aux.torque_mr) << ", \"induced_velocity_mps\": " << Num(t.aux.induced_velocity)
    << ", \"max_residual\": " << Num(t.max_residual) << "},\n";
  o << "  \"navigation\": {\"source\": " << common::JsonString(s.nav_from_truth ? "truth" : "filter")
    << ", \"updates_accepted_of_received\": " << common::JsonString(r.nav_stats) << "},\n";
  int n_faults = 0;
  for (const auto& e : r.events) n_faults += e.kind == "fault_onset";
  o << "  \"fault_onsets\": " << n_faults << ",\n";
  if (r.fdi) {
    o << "  \"fdi\": {\"bank\": " << common::JsonString(s.fdi.bank_file)
      << ", \"structure\": " << common::JsonString(fdi::BankStructureName(s.fdi.monitor.structure))
      << ", \"detector\": " << common::JsonString(fdi::DetectorTypeName(s.fdi.monitor.detector.type))
      << ", \"thresholds\": " << common::JsonString(s.fdi.thresholds_file)
      << ", \"reconfiguration\": " << (s.fdi.reconfigure ? "true" : "false") << "},\n";
    o << FdiOutcomeJson(r.faults, r.false_alarms) << ",\n";
  }
  o << "  \"controller\": {\"closed_loop_spectral_radius\": " << Num(r.controller_spectral_radius)
    << ", \"closed_loop_min_damping\": " << Num(r.controller_min_damping) << "}\n";
  o << "}\n";
  return o.str();
}

std::string EventsCsv(const RunResult& r) {
  std::string o = "t,kind,channel,detail\n";
  for (const auto& e : r.events)
    o += common::FormatDouble(e.t) + "," + common::CsvField(e.kind) + "," + common::CsvField(e.channel) + "," +
         common::CsvField(e.detail) + "\n";
  return o;
}

}  // namespace helisim::sim
