// `helisim import`: a PX4 ULog, or a folder of per-topic CSV files (ALFA), to helisim's CSV log
// format on a uniform, causal time grid; `--list` gives a first look at an unknown log.

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "common/errors.h"
#include "common/format.h"
#include "fdi/errors.h"
#include "logs/log_import.h"
#include "logs/ulog.h"
#include "sim/errors.h"
#include "tools/commands.h"

namespace helisim::tools {
namespace {

namespace fs = std::filesystem;

struct ImportArgs {
  std::string log;
  std::string out;
  std::string map;
  std::string maps_dir;
  double rate = 0.0, from = 0.0, to = 0.0;
  bool has_rate = false, has_from = false, has_to = false;
  bool list = false;
};

// The shipped maps: --maps-dir, else $HELISIM_MAPS_DIR, else scenarios/maps of the source tree this
// binary was built from.
std::string MapsDir(const ImportArgs& a) {
  if (!a.maps_dir.empty()) return a.maps_dir;
  if (const char* e = std::getenv("HELISIM_MAPS_DIR"); e && *e) return e;
  return HELISIM_DEFAULT_MAPS_DIR;  // the source tree's scenarios/maps (tools/CMakeLists.txt)
}

std::string Fixed(double v, int prec) { return common::FormatFixed(v, prec, nullptr); }

std::string Segments(const std::vector<logs::Segment>& s) {
  if (s.empty()) return "none found";
  std::string o;
  for (const auto& g : s) o += (o.empty() ? "" : ", ") + Fixed(g.from_s, 2) + " .. " + Fixed(g.to_s, 2) + " s";
  return o;
}

void PrintSkipped(std::ostream& os, const logs::ulog::ReadSummary& s, bool csv) {
  os << "skipped regions: " << (s.skipped.empty() ? "none" : std::to_string(s.skipped.size())) << "\n";
  for (const auto& r : s.skipped)
    os << "  " << (csv ? "line " : "offset ") << r.offset << ", " << r.bytes << " bytes: " << r.reason << "\n";
}

int RunList(const ImportArgs& a, const std::vector<logs::LogMap>& maps) {
  const bool csv = fs::is_directory(a.log);
  const logs::ulog::ULogContents c = logs::ReadLog(a.log, maps);
  const auto& h = c.summary.header;
  const double t0 = static_cast<double>(h.start_time_us);
  std::ostream& os = std::cout;
  if (csv) {
    os << "log: " << a.log << " (folder of per-topic CSV files; clock: %time, ns; t_log = s from the earliest %time "
       << h.start_time_us << " us)\n";
  } else {
    os << "log: " << a.log << " (ULog version " << int(h.version) << ", " << c.summary.bytes << " bytes, start time "
       << h.start_time_us << " us" << (h.magic_ok ? "" : ", BAD MAGIC") << ")\n";
    if (h.has_flags) {
      os << "flags: compat[0] 0x" << std::hex << int(h.compat_flags[0]) << " incompat[0] 0x" << int(h.incompat_flags[0])
         << std::dec;
      if (h.incompat_flags[0] & 1)
        os << " (appended data at " << h.appended_offsets[0] << ", " << h.appended_offsets[1] << ", "
           << h.appended_offsets[2] << ")";
      os << "\n";
    }
    os << "info (" << c.info.size() << "):\n";
    for (const auto& v : c.info) {
      std::string text = v.text;
      std::replace(text.begin(), text.end(), '\n', ' ');
      if (text.size() > 100) text = text.substr(0, 100) + "... (" + std::to_string(v.text.size()) + " characters)";
      os << "  " << v.key << " (" << v.type << ") = " << text << "\n";
    }
  }
  os << "topics (" << c.topics.size() << "):  name [instance]  messages  rate  t_log first..last\n";
  for (const auto& t : c.topics) {
    // messages stamped 0 were published without a clock: rate and span from the others
    const std::uint64_t stamped = t.count - t.zero_stamped;
    const std::uint64_t lo = t.zero_stamped ? t.min_stamped_us : t.min_us;
    const double span = stamped ? static_cast<double>(t.max_us - lo) * 1e-6 : 0.0;
    os << "  " << t.sub.topic << " [" << int(t.sub.multi_id) << "]  " << t.count << " msgs  ";
    if (stamped > 1 && span > 0)
      os << Fixed(static_cast<double>(stamped - 1) / span, 1) << " Hz";
    else
      os << "- Hz";
    if (stamped > 0)
      os << "  " << Fixed((static_cast<double>(lo) - t0) * 1e-6, 3) << " .. "
         << Fixed((static_cast<double>(t.max_us) - t0) * 1e-6, 3) << " s";
    if (t.zero_stamped == t.count && t.count > 0)
      os << "  every timestamp is 0 (no clock)";
    else if (t.zero_stamped > 0)
      os << "  (" << t.zero_stamped << " stamped 0, without a clock)";
    os << "\n    fields:";
    if (t.sub.format)
      for (const auto& f : t.sub.format->fields) os << " " << f.name;
    os << "\n";
  }
  if (!csv) {
    std::size_t changed = 0;
    for (const auto& [v, ts] : c.parameters) changed += ts != 0;
    os << "parameters (" << c.parameters.size() - changed << " initial, " << changed << " changed during the log, "
       << c.default_parameters.size() << " defaults):\n";
    for (const auto& [v, ts] : c.parameters) {
      os << "  " << v.key << " = " << v.text;
      if (ts != 0) os << "  (changed at t_log " << Fixed((static_cast<double>(ts) - t0) * 1e-6, 3) << " s)";
      os << "\n";
    }
    constexpr std::size_t kTextShown = 50;
    os << "logged text: " << c.texts.size() << " messages"
       << (c.texts.size() > kTextShown ? " (the first " + std::to_string(kTextShown) + " shown)" : std::string())
       << "\n";
    for (std::size_t i = 0; i < c.texts.size() && i < kTextShown; ++i)
      os << "  [" << Fixed((static_cast<double>(c.texts[i].timestamp_us) - t0) * 1e-6, 3) << " s] " << c.texts[i].text
         << "\n";
    os << "dropouts: " << c.summary.dropouts << " (" << c.summary.dropout_ms << " ms in total)\n";
  }
  PrintSkipped(os, c.summary, csv);
  const logs::LogMap* m = nullptr;
  try {
    m = &logs::SelectMap(maps, c, csv);
    os << "map: " << m->name << " (" << m->origin << ")\n";
  } catch (const common::InputError& e) {
    os << "map: none fits (" << e.what() << ")\n";
  }
  if (m) {
    std::string method;
    const auto seg = logs::DetectAirborne(c, m->airborne, &method);
    os << "airborne segments (t_log, " << method << "): " << Segments(seg) << "\n";
  }
  return 0;
}

int RunImport(const ImportArgs& a) {
  std::vector<logs::LogMap> maps;
  if (!a.map.empty())
    maps.push_back(logs::ReadLogMap(a.map));
  else
    maps = logs::ReadLogMapDir(MapsDir(a));
  if (a.list) return RunList(a, maps);
  if (a.out.empty()) throw fdi::OptionError("import: --out CSV is required (or --list)");
  const bool csv = fs::is_directory(a.log);
  const logs::ulog::ULogContents c = logs::ReadLog(a.log, maps);
  const logs::LogMap& m = a.map.empty() ? logs::SelectMap(maps, c, csv) : maps.front();
  logs::ImportOptions o;
  if (a.has_rate) o.rate_hz = a.rate;
  if (a.has_from) o.from_s = a.from;
  if (a.has_to) o.to_s = a.to;
  const logs::ImportedLog r = logs::Resample(c, m, o);
  {
    // whole or absent: written beside, renamed into place once complete
    const std::string part = a.out + ".part";
    std::ofstream f(part, std::ios::binary);
    if (!f) throw sim::OutputError("cannot write " + a.out);
    logs::WriteImportCsv(r, f);
    f.flush();
    f.close();
    if (!f) {
      std::remove(part.c_str());
      throw sim::OutputError("error while writing " + a.out + " (disk full?)");
    }
    if (std::rename(part.c_str(), a.out.c_str()) != 0) throw sim::OutputError("cannot rename " + part + " to " + a.out);
  }
  std::ostream& os = std::cout;
  const auto& tl = r.Column("t_log");
  os << "helisim import: " << a.log << " -> " << a.out << "\n";
  os << "  map " << m.name << " (" << m.origin << ")\n";
  os << "  " << r.rows() << " rows at " << r.rate_hz << " Hz, t_log " << Fixed(tl.front(), 3) << " .. "
     << Fixed(tl.back(), 3) << " s, " << r.names.size() << " columns\n";
  for (const auto& n : r.notes) os << "  " << n << "\n";
  os << "  airborne segments (t_log, " << r.airborne_method << "): " << Segments(r.airborne) << "\n";
  os << "  skipped regions while reading: " << c.summary.skipped.size() << "\n";
  for (const auto& s : c.summary.skipped)
    os << "    " << (csv ? "line " : "offset ") << s.offset << ", " << s.bytes << " bytes: " << s.reason << "\n";
  return 0;
}

}  // namespace

void RegisterImport(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<ImportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "import",
      "Convert a PX4 ULog (or a folder of per-topic CSV files, ALFA) to a helisim CSV log on a uniform, causal grid");
  cmd->add_option("log", args->log, "ULog file, or a folder of per-topic CSV files")->required();
  cmd->add_option("--out", args->out, "CSV file to write");
  cmd->add_option("--map", args->map, "map YAML (default: pick one of the shipped maps that fits the log)");
  cmd->add_option("--maps-dir", args->maps_dir,
                  "folder of maps to pick from (default: $HELISIM_MAPS_DIR, else scenarios/maps of the source tree)");
  CLI::Option* r =
      cmd->add_option("--rate", args->rate, "grid rate (Hz); default: mean rate of the map's IMU topic, rounded down");
  CLI::Option* f = cmd->add_option("--from", args->from, "first grid time (s from the log start, t_log)");
  CLI::Option* t = cmd->add_option("--to", args->to, "last grid time (s from the log start, t_log)");
  cmd->add_flag(
      "--list", args->list,
      "list topics, fields, counts, rates, info, parameters, text, dropouts, skipped regions, airborne segments");
  cmd->callback([args, r, f, t, &exit_code] {
    args->has_rate = r->count() > 0;
    args->has_from = f->count() > 0;
    args->has_to = t->count() > 0;
    exit_code = RunImport(*args);
  });
}

}  // namespace helisim::tools
