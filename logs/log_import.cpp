// Import of real logs: maps (YAML), the CSV folder reader, airborne segments, the causal resampler.
#include "logs/log_import.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <numeric>
#include <set>
#include <sstream>

#include "common/csv.h"
#include "common/file.h"
#include "common/format.h"
#include "common/yaml.h"

namespace helisim::logs {
namespace {

namespace fs = std::filesystem;
using ulog::TopicSeries;
using ulog::ULogContents;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---------- map parsing (through common/yaml.h's strict reader) ----------

// A finite number (maps have no use for .inf or .nan).
double Num(common::YamlMap& m, const char* key, double def) {
  return m.Number(key, def, std::numeric_limits<double>::lowest(), std::numeric_limits<double>::max());
}
double RequiredNum(common::YamlMap& m, const char* key) {
  return m.RequiredNumber(key, std::numeric_limits<double>::lowest(), std::numeric_limits<double>::max());
}

std::array<std::string, 3> Str3(common::YamlMap& m, const char* key) {
  const auto v = m.StringOrList(key);
  if (v.size() != 3) m.Fail(key, "expected 3 names");
  return {v[0], v[1], v[2]};
}

// scale (default 1) times sign (1 or -1, default 1)
double Scale(common::YamlMap& m) {
  double s = Num(m, "scale", 1.0);
  if (m.Has("sign")) {
    const double sg = Num(m, "sign", 1.0);
    if (sg != 1.0 && sg != -1.0) m.Fail("sign", "must be 1 or -1");
    s *= sg;
  }
  return s;
}

MapState ParseState(common::YamlMap& m) {
  m.CheckKeys({}, {"topic", "field", "equals", "not_equals", "scale", "sign", "margin_m", "ground"});
  MapState s;
  s.topics = m.StringOrList("topic");
  s.field = m.RequiredString("field");
  if (m.Has("equals")) s.equals = Num(m, "equals", 0.0);
  if (m.Has("not_equals")) {
    s.equals = Num(m, "not_equals", 0.0);
    s.negate = true;
  }
  return s;
}

LogMap MapOf(common::YamlMap& root, const std::string& origin) {
  root.CheckKeys(
      {}, {"name", "description", "priority", "source", "requires", "rate_group", "groups", "labels", "airborne"});
  LogMap m;
  m.origin = origin;
  m.name = root.RequiredString("name");
  m.description = root.String("description", "");
  m.priority =
      static_cast<int>(root.Integer("priority", 0, std::numeric_limits<int>::min(), std::numeric_limits<int>::max()));
  m.source = root.Choice("source", "ulog", {"ulog", "csv_folder"});
  if (root.Has("requires")) m.requires_topics = root.StringOrList("requires");
  m.rate_group = root.String("rate_group", "");
  if (!root.IsList("groups") && root.Has("groups")) root.Fail("groups", "must be a non-empty list");
  std::vector<common::YamlMap> groups = root.MapList("groups");
  if (groups.empty()) root.Fail("groups", "must be a non-empty list");
  std::set<std::string> names;
  auto add_name = [&](const std::string& n, common::YamlMap& at, const char* key) {
    if (!names.insert(n).second) at.Fail(key, "column '" + n + "' defined twice");
  };
  for (common::YamlMap& g : groups) {
    g.CheckKeys({}, {"group", "topic", "instance", "flag", "optional", "channels", "vectors", "geodetic", "valid"});
    MapGroup mg;
    mg.group = g.RequiredString("group");
    mg.topics = g.StringOrList("topic");
    mg.instance = static_cast<int>(g.Integer("instance", 0, 0, 255));
    mg.flag = g.Bool("flag", false);
    mg.optional = g.Bool("optional", false);
    if (mg.flag) add_name(mg.group + "_new", g, "flag");
    for (common::YamlMap& c : g.MapList("channels")) {
      c.CheckKeys({}, {"name", "field", "scale", "sign", "offset", "transform"});
      MapChannel ch;
      ch.name = c.RequiredString("name");
      ch.field = c.RequiredString("field");
      ch.scale = Scale(c);
      ch.offset = Num(c, "offset", 0.0);
      ch.transform = c.String("transform", "");
      if (!ch.transform.empty() && ch.transform != "pressure_to_altitude")
        c.Fail("transform", "unknown transform (known: pressure_to_altitude)");
      add_name(ch.name, c, "name");
      mg.channels.push_back(ch);
    }
    for (common::YamlMap& v : g.MapList("vectors")) {
      v.CheckKeys({}, {"names", "fields", "scale", "sign", "frame"});
      MapVector mv;
      mv.names = Str3(v, "names");
      mv.fields = Str3(v, "fields");
      mv.scale = Scale(v);
      const std::string fr = v.Choice("frame", "same", {"same", "flu_to_frd", "enu_to_ned"});
      mv.frame = fr == "flu_to_frd" ? VectorFrame::kFluToFrd
                                    : (fr == "enu_to_ned" ? VectorFrame::kEnuToNed : VectorFrame::kSame);
      for (const auto& n : mv.names) add_name(n, v, "names");
      mg.vectors.push_back(mv);
    }
    if (g.Has("geodetic")) {
      common::YamlMap d = g.Map("geodetic");
      d.CheckKeys({}, {"names", "lat", "lon", "alt", "deg_scale", "alt_scale"});
      MapGeodetic gd;
      if (d.Has("names")) gd.names = Str3(d, "names");
      gd.lat = d.RequiredString("lat");
      gd.lon = d.RequiredString("lon");
      gd.alt = d.RequiredString("alt");
      gd.deg_scale = Num(d, "deg_scale", gd.deg_scale);
      gd.alt_scale = Num(d, "alt_scale", gd.alt_scale);
      for (const auto& n : gd.names) add_name(n, d, "names");
      mg.geodetic = gd;
    }
    if (g.Has("valid")) {
      common::YamlMap va = g.Map("valid");
      va.CheckKeys({}, {"field", "min"});
      mg.valid_field = va.RequiredString("field");
      mg.valid_min = RequiredNum(va, "min");
    }
    if (mg.channels.empty() && mg.vectors.empty() && !mg.geodetic)
      g.FailHere("a group needs channels, vectors or geodetic");
    m.groups.push_back(mg);
  }
  if (!m.rate_group.empty() &&
      std::none_of(m.groups.begin(), m.groups.end(), [&](const MapGroup& g) { return g.group == m.rate_group; }))
    root.Fail("rate_group", "no group named '" + m.rate_group + "'");
  for (common::YamlMap& l : root.MapList("labels")) {
    l.CheckKeys({}, {"name", "topic", "field", "equals"});
    MapLabel ml;
    ml.name = l.RequiredString("name");
    ml.topics = l.StringOrList("topic");
    ml.field = l.RequiredString("field");
    ml.equals = Num(l, "equals", ml.equals);
    add_name(ml.name, l, "name");
    m.labels.push_back(ml);
  }
  if (root.Has("airborne")) {
    common::YamlMap a = root.Map("airborne");
    a.CheckKeys({}, {"airborne_when", "armed", "altitude"});
    if (a.Has("airborne_when")) {
      common::YamlMap w = a.Map("airborne_when");
      m.airborne.airborne_when = ParseState(w);
    }
    if (a.Has("armed")) {
      common::YamlMap w = a.Map("armed");
      m.airborne.armed = ParseState(w);
    }
    if (a.Has("altitude")) {
      common::YamlMap h = a.Map("altitude");
      m.airborne.altitude = ParseState(h);
      m.airborne.altitude_scale = Scale(h);
      m.airborne.margin_m = Num(h, "margin_m", m.airborne.margin_m);
      m.airborne.ground_is_zero = h.Choice("ground", "first", {"first", "zero"}) == "zero";
    }
  }
  return m;
}

// ---------- small helpers ----------

const ULogContents::TopicInfo* FindTopic(const ULogContents& log, const std::string& topic, int instance) {
  for (const auto& t : log.topics)
    if (t.sub.topic == topic && t.sub.multi_id == instance) return &t;
  return nullptr;
}

bool HasField(const ULogContents::TopicInfo& t, const std::string& field) {
  return t.sub.format && t.sub.format->FieldIndex(field) >= 0;
}

std::vector<std::string> GroupFields(const MapGroup& g) {
  std::vector<std::string> f;
  for (const auto& c : g.channels) f.push_back(c.field);
  for (const auto& v : g.vectors) f.insert(f.end(), v.fields.begin(), v.fields.end());
  if (g.geodetic) {
    f.push_back(g.geodetic->lat);
    f.push_back(g.geodetic->lon);
    f.push_back(g.geodetic->alt);
  }
  if (!g.valid_field.empty()) f.push_back(g.valid_field);
  return f;
}

std::string GroupMismatch(const MapGroup& g, const ULogContents& log) {
  std::string why;
  for (const auto& t : g.topics) {
    const auto* ti = FindTopic(log, t, g.instance);
    if (!ti || ti->count == 0) {
      why = "no data of topic '" + t + "' instance " + std::to_string(g.instance);
      continue;
    }
    for (const auto& f : GroupFields(g))
      if (!HasField(*ti, f)) {
        why = "topic '" + t + "' has no field '" + f + "'";
        goto next;
      }
    return "";
  next:;
  }
  return "group '" + g.group + "': " + why;
}

// Samples of a state (time us, value) from the first present alternative topic; empty if none.
std::vector<std::pair<std::uint64_t, double>> StateSamples(const ULogContents& log, const MapState& s) {
  std::vector<std::pair<std::uint64_t, double>> out;
  for (const auto& t : s.topics) {
    const TopicSeries* ts = log.Find(t, 0);
    if (!ts || ts->rows() == 0) continue;
    const int j = ts->FieldIndex(s.field);
    if (j < 0) continue;
    for (std::size_t i = 0; i < ts->rows(); ++i)
      out.emplace_back(ts->timestamp_us[i], ts->at(i, static_cast<std::size_t>(j)));
    std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    return out;
  }
  return out;
}

// A boolean step function: value at time t = state of the last event at or before t (false before).
struct Steps {
  std::vector<std::pair<std::uint64_t, bool>> ev;
  bool At(double t_us) const {
    bool v = false;
    for (const auto& e : ev) {  // used on small event lists only
      if (static_cast<double>(e.first) > t_us) break;
      v = e.second;
    }
    return v;
  }
};

Steps ToSteps(const std::vector<std::pair<std::uint64_t, double>>& s, const std::function<bool(double)>& pred) {
  Steps st;
  for (const auto& [t, v] : s) {
    const bool b = pred(v);
    if (st.ev.empty() || st.ev.back().second != b) st.ev.emplace_back(t, b);
  }
  return st;
}

Steps And(const Steps& a, const Steps& b) {
  std::set<std::uint64_t> times;
  for (const auto& e : a.ev) times.insert(e.first);
  for (const auto& e : b.ev) times.insert(e.first);
  Steps o;
  for (std::uint64_t t : times) {
    const bool v = a.At(static_cast<double>(t)) && b.At(static_cast<double>(t));
    if (o.ev.empty() || o.ev.back().second != v) o.ev.emplace_back(t, v);
  }
  return o;
}

Steps AirborneSteps(const ULogContents& log, const AirborneSpec& spec, std::string* method, std::uint64_t* end_us) {
  *end_us = 0;
  auto note_end = [&](const std::vector<std::pair<std::uint64_t, double>>& s) {
    if (!s.empty()) *end_us = std::max(*end_us, s.back().first);
  };
  auto state_pred = [](const MapState& s) {
    return [s](double v) { return s.negate ? v != s.equals : v == s.equals; };
  };
  if (spec.airborne_when) {
    const auto s = StateSamples(log, *spec.airborne_when);
    if (!s.empty()) {
      note_end(s);
      if (method)
        *method = "land detector (" + spec.airborne_when->topics.front() + "." + spec.airborne_when->field + ")";
      return ToSteps(s, state_pred(*spec.airborne_when));
    }
  }
  std::optional<Steps> armed, alt;
  if (spec.armed) {
    const auto s = StateSamples(log, *spec.armed);
    if (!s.empty()) {
      note_end(s);
      armed = ToSteps(s, state_pred(*spec.armed));
    }
  }
  if (spec.altitude) {
    const auto s = StateSamples(log, *spec.altitude);
    double ground = spec.ground_is_zero ? 0.0 : kNaN;
    for (const auto& e : s)
      if (std::isnan(ground) && std::isfinite(e.second)) ground = spec.altitude_scale * e.second;
    if (!s.empty() && std::isfinite(ground)) {
      note_end(s);
      const double sc = spec.altitude_scale, m = spec.margin_m;
      alt = ToSteps(s, [=](double v) { return std::isfinite(v) && sc * v - ground > m; });
    }
  }
  std::ostringstream mm;
  if (spec.altitude)
    mm << "altitude " << spec.altitude->topics.front() << "." << spec.altitude->field << " > "
       << (spec.ground_is_zero ? "0" : "first sample") << " + " << spec.margin_m << " m";
  if (armed && alt) {
    if (method) *method = "armed (" + spec.armed->topics.front() + "." + spec.armed->field + ") and " + mm.str();
    return And(*armed, *alt);
  }
  if (armed) {
    if (method) *method = "armed (" + spec.armed->topics.front() + "." + spec.armed->field + ")";
    return *armed;
  }
  if (alt) {
    if (method) *method = mm.str();
    return *alt;
  }
  if (method) *method = "none (no land detector, arming state or altitude in the log)";
  return {};
}

// ---------- CSV folder ----------

double ParseCell(const std::string& s) {
  if (s.empty()) return kNaN;
  const char* b = s.c_str();
  char* e = nullptr;
  const double v = std::strtod(b, &e);
  if (e == b) return kNaN;
  while (*e == ' ') ++e;
  return *e == '\0' ? v : kNaN;
}

}  // namespace

// ---------- public: maps ----------

LogMap ParseLogMap(const std::string& text, const std::string& origin) {
  return common::RethrowAs<LogMapError>([&] {
    common::YamlMap root = common::YamlMap::LoadDocument(text, origin);
    return MapOf(root, origin);
  });
}

LogMap ReadLogMap(const std::string& path) {
  const std::string text = common::RethrowAs<LogMapError>([&] { return common::ReadWholeFile(path, "map file"); });
  return ParseLogMap(text, path);
}

std::vector<LogMap> ReadLogMapDir(const std::string& dir) {
  std::vector<LogMap> maps;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw LogMapError(dir + ": not a folder of map files");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& p : files) maps.push_back(ReadLogMap(p.string()));
  std::stable_sort(maps.begin(), maps.end(), [](const LogMap& a, const LogMap& b) { return a.priority > b.priority; });
  return maps;
}

// ---------- public: reading ----------

ULogContents ReadCsvFolder(const std::string& dir) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file() && e.path().extension() == ".csv") files.push_back(e.path());
  if (ec) throw LogFormatError(dir + ": cannot list the folder: " + ec.message());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw LogFormatError(dir + ": no *.csv files in the folder");
  // common prefix of the stems, cut after its last '-'
  std::string prefix = files.front().stem().string();
  for (const auto& f : files) {
    const std::string s = f.stem().string();
    std::size_t i = 0;
    while (i < prefix.size() && i < s.size() && prefix[i] == s[i]) ++i;
    prefix.resize(i);
  }
  const std::size_t dash = prefix.rfind('-');
  prefix = files.size() > 1 && dash != std::string::npos ? prefix.substr(0, dash + 1) : "";

  ULogContents c;
  c.summary.origin = dir;
  std::uint64_t t0 = std::numeric_limits<std::uint64_t>::max();
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    if (!in) throw LogFormatError(f.string() + ": cannot open");
    std::ostringstream text;
    text << in.rdbuf();
    const std::string body = text.str();
    common::CsvReader reader(body);
    // a record's bytes as a line reader counts them: with its '\r' before the '\n', if any
    auto bytes = [&] {
      const std::string_view raw = reader.raw();
      const std::size_t end = static_cast<std::size_t>(raw.data() - body.data()) + raw.size();
      return raw.size() + (end < body.size() && body[end] == '\r' ? 1 : 0);
    };
    std::vector<std::string> header;
    if (!reader.Next(&header)) {
      c.summary.skipped.push_back({0, 0, f.filename().string() + ": empty file"});
      continue;
    }
    if (header.empty() || header[0] != "%time") {
      c.summary.skipped.push_back({1, bytes(), f.filename().string() + ":1: first column is not %time; file skipped"});
      continue;
    }
    TopicSeries ts;
    ts.topic = f.stem().string().substr(prefix.size());
    ts.fields.assign(header.begin() + 1, header.end());
    std::vector<std::string> cells;
    while (reader.Next(&cells)) {
      if (reader.raw().empty()) continue;
      const std::uint64_t lineno = static_cast<std::uint64_t>(reader.line());
      const char* tb = cells[0].c_str();
      char* te = nullptr;
      errno = 0;
      const long long ns = std::strtoll(tb, &te, 10);
      if (cells.size() != header.size() || te == tb || *te != '\0' || errno != 0 || ns < 0) {
        ulog::SkippedRegion r{
            lineno, bytes(),
            f.filename().string() + ":" + std::to_string(lineno) +
                (cells.size() != header.size()
                     ? ": " + std::to_string(cells.size()) + " fields, header has " + std::to_string(header.size())
                     : ": bad %time '" + cells[0] + "'") +
                "; row skipped"};
        c.summary.skipped.push_back(r);
        continue;
      }
      ts.timestamp_us.push_back(static_cast<std::uint64_t>(ns) / 1000u);
      for (std::size_t j = 1; j < cells.size(); ++j) ts.values.push_back(ParseCell(cells[j]));
    }
    auto fmt = std::make_shared<ulog::Format>();
    fmt->name = ts.topic;
    for (std::size_t j = 0; j < ts.fields.size(); ++j)
      fmt->fields.push_back({ts.fields[j], ulog::BaseType::kDouble, 8 * j});
    ULogContents::TopicInfo ti;
    ti.sub.topic = ts.topic;
    ti.sub.format = fmt;
    ti.count = ts.rows();
    if (ts.rows() > 0) {
      ti.first_us = ts.timestamp_us.front();
      ti.last_us = ts.timestamp_us.back();
      ti.min_us = *std::min_element(ts.timestamp_us.begin(), ts.timestamp_us.end());
      ti.max_us = *std::max_element(ts.timestamp_us.begin(), ts.timestamp_us.end());
      t0 = std::min(t0, ti.min_us);
    }
    c.summary.data_messages += ts.rows();
    c.topics.push_back(ti);
    c.series[{ts.topic, 0}] = std::move(ts);
  }
  if (c.summary.data_messages == 0) throw LogFormatError(dir + ": no data rows in any *.csv file");
  c.summary.header.start_time_us = t0;
  c.summary.header.magic_ok = true;
  return c;
}

ULogContents ReadLog(const std::string& path, const std::vector<LogMap>& maps) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return ReadCsvFolder(path);
  if (!fs::exists(path, ec)) throw LogFormatError(path + ": no such file or folder");
  std::set<std::string> keep;
  for (const auto& m : maps) {
    for (const auto& g : m.groups) keep.insert(g.topics.begin(), g.topics.end());
    for (const auto& l : m.labels) keep.insert(l.topics.begin(), l.topics.end());
    keep.insert(m.requires_topics.begin(), m.requires_topics.end());
    for (const auto* s : {&m.airborne.airborne_when, &m.airborne.armed, &m.airborne.altitude})
      if (*s) keep.insert((*s)->topics.begin(), (*s)->topics.end());
  }
  return ulog::CollectULogTopics(path, [&](const std::string& t, std::uint8_t) { return keep.count(t) > 0; });
}

std::string MapMismatch(const LogMap& map, const ULogContents& log) {
  for (const auto& t : map.requires_topics) {
    const auto* ti = FindTopic(log, t, 0);
    if (!ti || ti->count == 0) return "required topic '" + t + "' has no data";
  }
  for (const auto& g : map.groups) {
    if (g.optional) continue;
    const std::string why = GroupMismatch(g, log);
    if (!why.empty()) return why;
  }
  return "";
}

const LogMap& SelectMap(const std::vector<LogMap>& maps, const ULogContents& log, bool csv_folder) {
  std::string why;
  for (const auto& m : maps) {
    if ((m.source == "csv_folder") != csv_folder) {
      why += "\n  " + m.name + ": for " + m.source + " sources";
      continue;
    }
    const std::string w = MapMismatch(m, log);
    if (w.empty()) return m;
    why += "\n  " + m.name + ": " + w;
  }
  throw InputError(log.summary.origin + ": no map fits this log; pass one with --map. Maps tried:" +
                   (why.empty() ? std::string(" none") : why));
}

namespace {
// The segments of airborne steps, in s from the log start t0_us; one still open ends at end_us.
std::vector<Segment> SegmentsOf(const Steps& st, std::uint64_t end_us, std::uint64_t t0_us) {
  const double t0 = static_cast<double>(t0_us);
  std::vector<Segment> out;
  std::optional<std::uint64_t> on;
  for (const auto& [t, v] : st.ev) {
    if (v && !on) on = t;
    if (!v && on) {
      out.push_back({(static_cast<double>(*on) - t0) * 1e-6, (static_cast<double>(t) - t0) * 1e-6});
      on.reset();
    }
  }
  if (on) out.push_back({(static_cast<double>(*on) - t0) * 1e-6, (static_cast<double>(end_us) - t0) * 1e-6});
  return out;
}
}  // namespace

std::vector<Segment> DetectAirborne(const ULogContents& log, const AirborneSpec& spec, std::string* method) {
  std::uint64_t end_us = 0;
  const Steps st = AirborneSteps(log, spec, method, &end_us);
  return SegmentsOf(st, end_us, log.summary.header.start_time_us);
}

double NiceRate(double r) {
  if (!(r > 0) || !std::isfinite(r))
    throw InputError("cannot derive a grid rate from a rate of " + common::FormatShortest(r) + " Hz");
  const double target = 1.05 * r;
  double best = 0;
  for (int e = -3; e <= 6; ++e)
    for (double m : {1.0, 2.0, 2.5, 4.0, 5.0}) {
      const double c = m * std::pow(10.0, e);
      if (c <= target) best = std::max(best, c);
    }
  return best;
}

const std::vector<double>& ImportedLog::Column(const std::string& n) const {
  for (std::size_t j = 0; j < names.size(); ++j)
    if (names[j] == n) return columns[j];
  throw MissingColumnError("imported log has no column '" + n + "'");
}

// ---------- resampler ----------

ImportedLog Resample(const ULogContents& log, const LogMap& map, const ImportOptions& opt) {
  ImportedLog out;
  out.map_name = map.name;
  const std::string& origin = log.summary.origin;
  const double start_us = static_cast<double>(log.summary.header.start_time_us);

  // Per group: converted samples, time-sorted.
  struct G {
    const MapGroup* spec = nullptr;
    std::vector<std::string> names;
    std::vector<std::uint64_t> t;
    std::vector<double> v;  // row-major, names.size() per sample
  };
  std::vector<G> gs;
  for (const auto& g : map.groups) {
    std::string topic;
    for (const auto& cand : g.topics) {
      const auto* ti = FindTopic(log, cand, g.instance);
      if (!ti || ti->count == 0) continue;
      bool ok = true;
      for (const auto& f : GroupFields(g)) ok = ok && HasField(*ti, f);
      if (ok) {
        topic = cand;
        break;
      }
    }
    if (topic.empty()) {
      if (g.optional) {
        out.notes.push_back("group '" + g.group + "' left out: " + GroupMismatch(g, log));
        continue;
      }
      throw InputError(origin + ": map '" + map.name + "' (" + map.origin + "): " + GroupMismatch(g, log));
    }
    const TopicSeries* ts = log.Find(topic, static_cast<std::uint8_t>(g.instance));
    if (!ts || ts->rows() == 0) throw InputError(origin + ": topic '" + topic + "' was not kept while reading");
    out.notes.push_back("group '" + g.group + "': " + topic +
                        (g.instance ? " instance " + std::to_string(g.instance) : "") + ", " +
                        std::to_string(ts->rows()) + " samples");
    G gg;
    gg.spec = &g;
    auto col = [&](const std::string& f) { return static_cast<std::size_t>(ts->FieldIndex(f)); };
    for (const auto& c : g.channels) gg.names.push_back(c.name);
    for (const auto& v : g.vectors) gg.names.insert(gg.names.end(), v.names.begin(), v.names.end());
    if (g.geodetic) gg.names.insert(gg.names.end(), g.geodetic->names.begin(), g.geodetic->names.end());
    std::vector<std::size_t> order(ts->rows());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return ts->timestamp_us[a] < ts->timestamp_us[b]; });
    bool have_ref = false;
    double lat0 = 0, lon0 = 0, h0 = 0, rm = 0, rn = 0;
    const std::size_t vcol = g.valid_field.empty() ? 0 : col(g.valid_field);
    // field indices looked up once, not per sample
    std::vector<std::size_t> channel_col;
    std::vector<char> to_altitude;  // the transform, decided once (ParseLogMap checked its name)
    for (const auto& c : g.channels) {
      channel_col.push_back(col(c.field));
      to_altitude.push_back(c.transform == "pressure_to_altitude");
    }
    std::vector<std::array<std::size_t, 3>> vector_col;
    for (const auto& v : g.vectors) vector_col.push_back({col(v.fields[0]), col(v.fields[1]), col(v.fields[2])});
    std::array<std::size_t, 3> geo_col{};
    if (g.geodetic) geo_col = {col(g.geodetic->lat), col(g.geodetic->lon), col(g.geodetic->alt)};
    std::size_t ignored = 0;
    for (std::size_t i : order) {
      if (!g.valid_field.empty() && !(ts->at(i, vcol) >= g.valid_min)) {
        ++ignored;
        continue;
      }
      gg.t.push_back(ts->timestamp_us[i]);
      for (std::size_t ci = 0; ci < g.channels.size(); ++ci) {
        const auto& c = g.channels[ci];
        double x = c.scale * ts->at(i, channel_col[ci]) + c.offset;
        if (to_altitude[ci]) x = 44330.77 * (1.0 - std::pow(x / 101325.0, 0.190263));
        gg.v.push_back(x);
      }
      for (std::size_t vi = 0; vi < g.vectors.size(); ++vi) {
        const auto& v = g.vectors[vi];
        const auto& vc = vector_col[vi];
        const double a = v.scale * ts->at(i, vc[0]), b = v.scale * ts->at(i, vc[1]), cc = v.scale * ts->at(i, vc[2]);
        switch (v.frame) {
          case VectorFrame::kSame:
            gg.v.insert(gg.v.end(), {a, b, cc});
            break;
          case VectorFrame::kFluToFrd:
            gg.v.insert(gg.v.end(), {a, -b, -cc});
            break;
          case VectorFrame::kEnuToNed:
            gg.v.insert(gg.v.end(), {b, a, -cc});
            break;
        }
      }
      if (g.geodetic) {
        const double deg = M_PI / 180.0;
        const double lat = g.geodetic->deg_scale * ts->at(i, geo_col[0]) * deg;
        const double lon = g.geodetic->deg_scale * ts->at(i, geo_col[1]) * deg;
        const double h = g.geodetic->alt_scale * ts->at(i, geo_col[2]);
        if (!have_ref && std::isfinite(lat) && std::isfinite(lon) && std::isfinite(h)) {
          have_ref = true;
          lat0 = lat, lon0 = lon, h0 = h;
          // WGS-84 radii of curvature at lat0
          const double a_e = 6378137.0, e2 = 6.69437999014e-3;
          const double s = std::sin(lat0), w = std::sqrt(1.0 - e2 * s * s);
          rn = a_e / w;
          rm = a_e * (1.0 - e2) / (w * w * w);
          out.notes.push_back("group '" + g.group + "': NED origin at the first fix lat " +
                              common::FormatShortest(lat0 / deg) + " deg, lon " + common::FormatShortest(lon0 / deg) +
                              " deg, alt " + common::FormatShortest(h0) + " m");
        }
        double dlon = lon - lon0;
        if (dlon > M_PI) dlon -= 2 * M_PI;
        if (dlon < -M_PI) dlon += 2 * M_PI;
        gg.v.insert(gg.v.end(), {(lat - lat0) * (rm + h0), dlon * (rn + h0) * std::cos(lat0), -(h - h0)});
      }
    }
    if (ignored)
      out.notes.push_back("group '" + g.group + "': " + std::to_string(ignored) + " samples with " + g.valid_field +
                          " < " + common::FormatShortest(g.valid_min) + " ignored");
    if (gg.t.empty()) {
      if (g.optional) {
        out.notes.push_back("group '" + g.group + "' left out: no valid sample");
        continue;
      }
      throw InputError(origin + ": group '" + g.group + "' (" + topic + ") has no valid sample");
    }
    gs.push_back(std::move(gg));
  }
  if (gs.empty())
    throw InputError(origin + ": map '" + map.name + "' (" + map.origin + "): none of its groups has data in this log");

  // Grid.
  double rate = 0;
  if (opt.rate_hz) {
    rate = *opt.rate_hz;
    if (!(rate > 0) || !std::isfinite(rate)) throw OptionError("--rate must be > 0 Hz");
  } else {
    const G* rg = nullptr;
    for (const auto& g : gs)
      if (g.spec->group == map.rate_group) rg = &g;
    if (!rg) rg = &gs.front();
    if (rg->t.size() < 2 || rg->t.back() == rg->t.front())
      throw InputError(origin + ": group '" + rg->spec->group + "' has too few samples to derive a rate; pass --rate");
    const double mean =
        static_cast<double>(rg->t.size() - 1) / (static_cast<double>(rg->t.back() - rg->t.front()) * 1e-6);
    rate = NiceRate(mean);
    out.notes.push_back("rate " + common::FormatShortest(rate) + " Hz from the mean rate " +
                        common::FormatShortest(mean) + " Hz of group '" + rg->spec->group + "'");
  }
  out.rate_hz = rate;
  double t_first = 0, t_last = std::numeric_limits<double>::infinity();
  for (const auto& g : gs) {
    t_first = std::max(t_first, static_cast<double>(g.t.front()));
    t_last = std::min(t_last, static_cast<double>(g.t.back()));
  }
  if (opt.from_s) t_first = std::max(t_first, start_us + *opt.from_s * 1e6);
  if (opt.to_s) t_last = std::min(t_last, start_us + *opt.to_s * 1e6);
  if (opt.from_s && opt.to_s && *opt.from_s > *opt.to_s) throw OptionError("--from must not be after --to");
  if (!(t_last >= t_first))
    throw InputError(origin + ": no time at which every mapped group has data (groups overlap from t_log " +
                     common::FormatShortest((t_first - start_us) * 1e-6) + " s to " +
                     common::FormatShortest((t_last - start_us) * 1e-6) + " s)");
  const double period_us = 1e6 / rate;
  const std::size_t n = static_cast<std::size_t>(std::floor((t_last - t_first) / period_us + 1e-9)) + 1;
  if (n > 200'000'000) throw OptionError("--rate gives " + std::to_string(n) + " rows; too many");

  out.names = {"t", "t_log"};
  std::vector<std::vector<double>> cols(2, std::vector<double>(n));
  for (std::size_t k = 0; k < n; ++k) {
    cols[0][k] = static_cast<double>(k) / rate;
    cols[1][k] = (t_first + static_cast<double>(k) * period_us - start_us) * 1e-6;
  }
  auto tick = [&](std::size_t k) { return t_first + static_cast<double>(k) * period_us; };
  for (const auto& g : gs) {
    const std::size_t m = g.names.size();
    const std::size_t base = cols.size();
    for (const auto& nm : g.names) out.names.push_back(nm);
    cols.resize(base + m + (g.spec->flag ? 1 : 0), std::vector<double>(n, kNaN));
    if (g.spec->flag) out.names.push_back(g.spec->group + "_new");
    std::size_t j = 0;  // first sample not yet consumed
    for (std::size_t k = 0; k < n; ++k) {
      const double tk = tick(k), tprev = tk - period_us;
      bool fresh = false;
      while (j < g.t.size() && static_cast<double>(g.t[j]) <= tk) {
        fresh = fresh || static_cast<double>(g.t[j]) > tprev;
        ++j;
      }
      if (j > 0)
        for (std::size_t c = 0; c < m; ++c) cols[base + c][k] = g.v[(j - 1) * m + c];
      if (g.spec->flag) cols[base + m][k] = fresh ? 1.0 : 0.0;
    }
  }
  for (const auto& l : map.labels) {
    MapState s{l.topics, l.field, l.equals, false};
    const auto samples = StateSamples(log, s);
    if (samples.empty()) {
      out.notes.push_back("label '" + l.name + "' left out: no " + l.topics.front() + "." + l.field + " in the log");
      continue;
    }
    std::optional<std::uint64_t> onset;
    for (const auto& [t, v] : samples)
      if (v == l.equals) {
        onset = t;
        break;
      }
    out.names.push_back(l.name);
    cols.emplace_back(n);
    for (std::size_t k = 0; k < n; ++k) cols.back()[k] = onset && static_cast<double>(*onset) <= tick(k) ? 1.0 : 0.0;
    out.notes.push_back(
        "label '" + l.name + "': " +
        (onset ? "onset at t_log " + common::FormatShortest((static_cast<double>(*onset) - start_us) * 1e-6) + " s"
               : std::string("never set")));
  }
  std::uint64_t end_us = 0;
  const Steps air = AirborneSteps(log, map.airborne, &out.airborne_method, &end_us);
  out.airborne = SegmentsOf(air, end_us, log.summary.header.start_time_us);
  out.names.push_back("airborne");
  cols.emplace_back(n);
  std::size_t e = 0;
  bool state = false;
  for (std::size_t k = 0; k < n; ++k) {
    while (e < air.ev.size() && static_cast<double>(air.ev[e].first) <= tick(k)) state = air.ev[e++].second;
    cols.back()[k] = state ? 1.0 : 0.0;
  }
  out.columns = std::move(cols);
  return out;
}

void WriteImportCsv(const ImportedLog& log, std::ostream& os) {
  std::string line;
  for (std::size_t j = 0; j < log.names.size(); ++j) {
    if (j) line += ',';
    common::AppendCsvField(&line, log.names[j]);
  }
  os << line << "\n";
  const std::size_t n = log.rows();
  for (std::size_t k = 0; k < n; ++k) {
    line.clear();
    for (std::size_t j = 0; j < log.columns.size(); ++j) {
      if (j) line += ',';
      common::AppendShortest(&line, log.columns[j][k]);
    }
    line += '\n';
    os << line;
  }
}

}  // namespace helisim::logs
