#include "sim/scenario.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "fdi/errors.h"
#include "fdi/io/model_io.h"
#include "sim/errors.h"
#include "sim/fdi_config.h"

namespace helisim::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDeg = M_PI / 180.0;

// Returns the sensor file the vehicle file names (resolved), or "".
std::string ReadVehicle(common::YamlMap m, dynamics::VehicleParams* v, dynamics::SkidParams* skids) {
  m.Fields(dynamics::VehicleParamSpecs(), v);
  const std::string sensors = m.String("sensors", "");
  *skids = dynamics::SkidParamsFor(*v, *skids);
  common::YamlMap sk = m.Map("skids");
  for (const auto& f : dynamics::SkidParamSpecs()) {
    if (std::string(f.key) == "skid_height") continue;  // the vehicle's skid_height is the one place
    skids->*(f.member) = sk.Number(f.key, skids->*(f.member), f.min, f.max, f.unit);
  }
  sk.Finish();
  const std::string bad = dynamics::ValidateSkidParams(*skids);
  if (!bad.empty()) m.FailHere("skids: " + bad);
  m.Finish();
  return sensors.empty() ? "" : m.Resolve(sensors);
}

void ReadSensors(common::YamlMap m, double control_dt, sensors::SensorParams* sp) {
  {
    common::YamlMap b = m.Map("imu");
    b.Fields(sensors::ImuParamSpecs(), &sp->imu);
    b.Finish();
  }
  {
    common::YamlMap b = m.Map("mag");
    b.Fields(sensors::MagParamSpecs(), &sp->mag);
    b.Finish();
  }
  {
    common::YamlMap b = m.Map("gps");
    b.Fields(sensors::GpsParamSpecs(), &sp->gps);
    b.Finish();
  }
  {
    common::YamlMap b = m.Map("sonar");
    b.Fields(sensors::SonarParamSpecs(), &sp->sonar);
    b.Finish();
  }
  {
    common::YamlMap b = m.Map("rpm");
    b.Fields(sensors::RpmParamSpecs(), &sp->rpm);
    b.Finish();
  }
  {
    common::YamlMap b = m.Map("baro");
    b.Fields(sensors::BaroParamSpecs(), &sp->baro);
    b.Finish();
  }
  // noise: group targets first (each sets all its channels), then channel targets, field by field
  common::YamlMap noise = m.Map("noise");
  const char* groups[] = {"gyro", "acc", "mag", "gps_pos", "gps_vel", "sonar", "rpm", "baro"};
  for (const char* g : groups) {
    if (!noise.Has(g)) continue;
    const std::vector<sensors::Channel> chans = sensors::ResolveTarget(g);
    sensors::ChannelNoise cn = sp->noise[chans.front()];
    common::YamlMap gm = noise.Map(g);
    gm.Fields(sensors::ChannelNoiseSpecs(), &cn);
    gm.Finish();
    for (sensors::Channel c : chans) {
      // the group's keys given in the file apply to each channel; others keep the channel's own
      for (const auto& f : sensors::ChannelNoiseSpecs())
        if (gm.Has(f.key)) sp->noise[c].*(f.member) = cn.*(f.member);
    }
  }
  for (int i = 0; i < sensors::kNumChannels; ++i) {
    const auto c = static_cast<sensors::Channel>(i);
    const char* name = sensors::ChannelName(c);
    if (!noise.Has(name)) continue;
    common::YamlMap cm = noise.Map(name);
    cm.Fields(sensors::ChannelNoiseSpecs(), &sp->noise[c]);
    cm.Finish();
  }
  noise.Finish();
  const std::string bad = sensors::ValidateSensorParams(*sp, control_dt);
  if (!bad.empty()) m.FailHere(bad);
  m.Finish();
}

Eigen::Vector3d Vec3(common::YamlMap& m, const std::string& key, const Eigen::Vector3d& def, double lim,
                     const std::string& unit) {
  const auto v = m.Numbers(key, {def.x(), def.y(), def.z()}, 3, -lim, lim, unit);
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

void ReadWorld(common::YamlMap m, WorldParams* w) {
  std::vector<std::string> types = {"flat", "slope", "height_field", "mesh"};
  ParseTerrainType(m.Choice("terrain", "flat", types), &w->terrain);
  {
    common::YamlMap f = m.Map("flat");
    f.Fields(FlatTerrainParamSpecs(), &w->flat);
    f.Finish();
  }
  if (w->terrain == TerrainType::kSlope || m.Has("slope")) {
    common::YamlMap sl = m.Map("slope");
    w->slope.normal_W = Vec3(sl, "normal_W", w->slope.normal_W, 1e5, "-");
    w->slope.point_W = Vec3(sl, "point_W", w->slope.point_W, 1e5, "m");
    sl.Finish();
  }
  if (w->terrain == TerrainType::kHeightField || m.Has("height_field")) {
    common::YamlMap h = m.Map("height_field");
    h.Fields(HeightFieldParamSpecs(), &w->height_field);
    w->height_field.n_north = static_cast<int>(h.Integer("n_north", w->height_field.n_north, 2, 4096));
    w->height_field.n_east = static_cast<int>(h.Integer("n_east", w->height_field.n_east, 2, 4096));
    w->height_field.elevation = h.NumberList("elevation", w->height_field.elevation, 4, -1e4, 1e4, "m");
    h.Finish();
  }
  if (w->terrain == TerrainType::kMesh || m.Has("mesh")) {
    common::YamlMap ms = m.Map("mesh");
    const auto v = ms.NumberList("vertices_W", {}, 9, -1e5, 1e5, "m");
    if (v.size() % 3 != 0) ms.Fail("vertices_W", "expected 3 numbers (north, east, down) per vertex");
    w->mesh.vertices_W.clear();
    for (size_t i = 0; i + 2 < v.size(); i += 3) w->mesh.vertices_W.emplace_back(v[i], v[i + 1], v[i + 2]);
    const auto idx = ms.NumberList("indices", {}, 3, 0, 1e9);
    if (idx.size() % 3 != 0) ms.Fail("indices", "expected 3 vertex indices per triangle");
    w->mesh.indices.clear();
    for (double d : idx) {
      if (d != std::floor(d)) ms.Fail("indices", "vertex indices are integers");
      w->mesh.indices.push_back(static_cast<int>(d));
    }
    ms.Finish();
  }
  for (common::YamlMap b : m.MapList("boxes")) {
    BoxObstacle box;
    box.name = b.String("name", "");
    box.centre_W = Vec3(b, "centre_W", box.centre_W, 1e5, "m");
    box.half_extents = Vec3(b, "half_extents", box.half_extents, 1e4, "m");
    b.Fields(BoxObstacleSpecs(), &box);
    b.Finish();
    w->boxes.push_back(box);
  }
  const std::string bad = ValidateWorldParams(*w);
  if (!bad.empty()) m.FailHere(bad);
  m.Finish();
}

void ReadNavigation(common::YamlMap m, const sensors::SensorParams& sp, bool* from_truth, NavParams* nav) {
  *from_truth = m.Choice("source", "filter", {"filter", "truth"}) == "truth";
  // the flight software knows its installation: lever arms and latency default to the sensors'
  nav->gps_lever_x = sp.gps.pos_x;
  nav->gps_lever_y = sp.gps.pos_y;
  nav->gps_lever_z = sp.gps.pos_z;
  nav->gps_latency = sp.gps.latency;
  nav->sonar_lever_x = sp.sonar.pos_x;
  nav->sonar_lever_y = sp.sonar.pos_y;
  nav->sonar_lever_z = sp.sonar.pos_z;
  m.Fields(NavParamSpecs(), nav);
  m.Finish();
}

sensors::FaultSpec ReadFault(common::YamlMap m, double duration) {
  sensors::FaultSpec f;
  f.target = m.RequiredString("channel");
  if (sensors::ResolveTarget(f.target).empty())
    m.Fail("channel", std::string("unknown channel or sensor (known: ") + sensors::KnownTargetsText() + ")");
  const std::string type = m.Choice("type", "", sensors::FaultTypeNames());
  sensors::ParseFaultType(type, &f.type);
  f.has_value = m.Has("value");
  f.duration = std::numeric_limits<double>::infinity();
  // each type has its own magnitude keys; another type's key is a mistake, not something to ignore
  static const std::map<std::string, std::set<std::string>> kTypeKeys = {
      {"stuck", {"value"}}, {"drift", {"offset", "rate"}}, {"multiplicative", {"factor"}},
      {"noise", {"sigma"}}, {"spikes", {"rate", "size"}},  {"intermittent", {"rate", "dropout_duration"}},
      {"delay", {"delay"}}};
  const std::set<std::string>& own = kTypeKeys.at(type);
  for (const auto& spec : sensors::FaultSpecNumberSpecs()) {
    const std::string key = spec.key;
    if (key == "start" || key == "duration" || own.count(key) || !m.Has(key)) continue;
    std::string list;
    for (const auto& k : own) list += (list.empty() ? "" : ", ") + k;
    m.Fail(key, "not a key of a " + type + " fault (its keys: " + list + ")");
  }
  for (const auto& spec : sensors::FaultSpecNumberSpecs()) {
    if (std::string(spec.key) == "start") {
      f.start = m.RequiredNumber("start", 0.0, 1e6, "s");
      if (f.start >= duration)
        m.Fail("start", "the fault starts after the end of the run (" + common::FormatDouble(duration) + " s)");
      continue;
    }
    if (std::string(spec.key) == "duration" && !m.Has("duration")) continue;  // permanent
    if (!m.Has(spec.key)) continue;  // keep the type's neutral default (factor 1, offset 0, ...)
    f.*(spec.member) = m.Number(spec.key, f.*(spec.member), spec.min, spec.max, spec.unit);
  }
  f.fraction = m.Bool("fraction", false);
  const size_t n = sensors::ResolveTarget(f.target).size();
  if (f.fraction) {
    if (m.Has("reference_max") && m.Has("reference_from"))
      m.Fail("reference_from", "give reference_max or reference_from, not both");
    if (m.Has("reference_from")) {
      // the identification flight's max |c - c_offset| per output, from a model or bank file
      const std::string file = m.Resolve(m.String("reference_from", ""));
      fdi::Bank bank;
      try {
        bank = CachedModelOrBankFile(file);
      } catch (const fdi::InputError& e) {
        m.Fail("reference_from", std::string("cannot read the model or bank file: ") + e.what());
      }
      for (sensors::Channel c : sensors::ResolveTarget(f.target)) {
        bool found = false;
        for (const auto& model : bank.models) {
          for (size_t j = 0; j < model.outputs.size() && !found; ++j) {
            if (model.outputs[j] == sensors::ChannelName(c)) {
              f.reference_max.push_back(model.output_max_deviation[static_cast<Eigen::Index>(j)]);
              found = true;
            }
          }
          if (found) break;
        }
        if (!found) m.Fail("reference_from", std::string("'") + file + "' has no output " + sensors::ChannelName(c));
      }
    } else if (m.Has("reference_max")) {
      // one number for every channel of the target, or one per channel
      if (m.IsList("reference_max"))
        f.reference_max = m.Numbers("reference_max", {}, n, 1e-12, 1e12);
      else
        f.reference_max = {m.Number("reference_max", 1.0, 1e-12, 1e12)};
    } else {
      m.FailHere(
          "fraction: true needs reference_max (number or one per channel) or reference_from (a model or bank file)");
    }
  }
  m.Finish();
  const std::string bad = sensors::ValidateFaultSpec(f, duration);
  if (!bad.empty()) m.FailHere(bad);
  return f;
}

void ReadEnvironment(common::YamlMap m, dynamics::Environment* e) {
  e->gravity = m.Number("gravity", e->gravity, 0.0, 20.0, "m/s^2");
  e->air_density = m.Number("air_density", e->air_density, 0.5, 1.5, "kg/m^3");
  m.Finish();
}

void ReadInitial(common::YamlMap m, InitialCondition* ic) {
  ic->north = m.Number("north", ic->north, -1e5, 1e5, "m");
  ic->east = m.Number("east", ic->east, -1e5, 1e5, "m");
  ic->altitude = m.Number("altitude", ic->altitude, 0.0, 3000.0, "m");  // <= skid height: on the ground
  ic->heading = m.Number("heading_deg", ic->heading / kDeg, -360.0, 360.0, "deg") * kDeg;
  m.Finish();
}

void ReadIntegrator(common::YamlMap m, IntegratorOptions* o) {
  const std::string method = m.Choice("method", IntegratorMethodName(o->method), IntegratorMethodNames());
  ParseIntegratorMethod(method, &o->method);
  o->rtol = m.Number("rtol", o->rtol, 1e-14, 1e-1);
  o->atol = m.Number("atol", o->atol, 1e-16, 1.0);
  o->fixed_step = m.Number("fixed_step", o->fixed_step, 1e-6, 1.0, "s");
  if (m.Has("erk_table")) {
    std::vector<std::string> names = ErkTableNames();
    o->erk_table = m.Choice("erk_table", "", names);
  }
  m.Finish();
}

void ReadWind(common::YamlMap m, WindParams* w, std::vector<GustParams>* gusts) {
  m.Fields(WindParamSpecs(), w);
  const std::string bad = ValidateWind(*w);
  if (!bad.empty()) m.FailHere(bad);
  for (common::YamlMap g : m.MapList("gusts")) {
    GustParams gp;
    g.Fields(GustParamSpecs(), &gp);
    const auto v = g.Numbers("v_W", {0.0, 0.0, 0.0}, 3, -50.0, 50.0, "m/s");
    gp.v_W = Eigen::Vector3d(v[0], v[1], v[2]);
    g.Finish();
    const std::string gust_error = ValidateGust(gp);
    if (!gust_error.empty()) g.FailHere(gust_error);
    gusts->push_back(gp);
  }
  m.Finish();
}

void ReadController(common::YamlMap m, ControllerParams* c) {
  m.Fields(ControllerParamSpecs(), c);
  m.Finish();
}

void ReadSafety(common::YamlMap m, SafetyLimits* s) {
  s->max_tilt = m.Number("max_tilt_deg", s->max_tilt / kDeg, 1.0, 180.0, "deg") * kDeg;
  s->max_rate = m.Number("max_rate", s->max_rate, 0.1, 100.0, "rad/s");
  s->max_speed = m.Number("max_speed", s->max_speed, 0.1, 200.0, "m/s");
  s->max_distance = m.Number("max_distance", s->max_distance, 1.0, 1e6, "m");
  s->min_rotor_speed = m.Number("min_rotor_speed", s->min_rotor_speed, 0.0, 1000.0, "rad/s");
  m.Finish();
}

Setpoint ReadSetpoint(common::YamlMap m, const InitialCondition& ic) {
  Setpoint sp;
  sp.t0 = m.RequiredNumber("t", 0.0, 1e6, "s");
  sp.p_W.x() = m.Number("north", ic.north, -1e5, 1e5, "m");
  sp.p_W.y() = m.Number("east", ic.east, -1e5, 1e5, "m");
  sp.p_W.z() = -m.Number("altitude", ic.altitude, 0.0, 3000.0, "m");
  sp.heading = m.Number("heading_deg", ic.heading / kDeg, -360.0, 360.0, "deg") * kDeg;
  sp.v_W.x() = m.Number("v_north", 0.0, -30.0, 30.0, "m/s");
  sp.v_W.y() = m.Number("v_east", 0.0, -30.0, 30.0, "m/s");
  sp.v_W.z() = m.Number("v_down", 0.0, -5.0, 5.0, "m/s");
  m.Finish();
  return sp;
}

void ReadReference(common::YamlMap m, ReferenceLimits* r, TrackingLimits* t) {
  r->max_speed = m.Number("max_speed", r->max_speed, 0.1, 30.0, "m/s");
  r->max_climb_rate = m.Number("max_climb_rate", r->max_climb_rate, 0.05, 5.0, "m/s");
  r->max_acceleration = m.Number("max_acceleration", r->max_acceleration, 0.05, 5.0, "m/s^2");
  r->max_jerk = m.Number("max_jerk", r->max_jerk, 0.05, 50.0, "m/s^3");
  r->max_vertical_acc = m.Number("max_vertical_acc", r->max_vertical_acc, 0.05, 5.0, "m/s^2");
  r->max_vertical_jerk = m.Number("max_vertical_jerk", r->max_vertical_jerk, 0.05, 50.0, "m/s^3");
  r->max_yaw_rate = m.Number("max_yaw_rate_deg", r->max_yaw_rate / kDeg, 1.0, 180.0, "deg/s") * kDeg;
  r->max_yaw_acc = m.Number("max_yaw_acc_deg", r->max_yaw_acc / kDeg, 1.0, 720.0, "deg/s^2") * kDeg;
  r->max_yaw_jerk = m.Number("max_yaw_jerk_deg", r->max_yaw_jerk / kDeg, 1.0, 3600.0, "deg/s^3") * kDeg;
  t->max_pos_error = m.Number("max_pos_error", t->max_pos_error, 0.1, 1e3, "m");
  t->max_vel_error = m.Number("max_vel_error", t->max_vel_error, 0.1, 1e3, "m/s");
  t->max_command_tilt = m.Number("max_command_tilt_deg", t->max_command_tilt / kDeg, 1.0, 60.0, "deg") * kDeg;
  m.Finish();
}

MissionItem ReadMissionItem(common::YamlMap m, const InitialCondition& ic) {
  MissionItem it;
  const std::string type = m.Choice("type", "waypoint", {"waypoint", "forward_backward", "up_down"});
  if (type == "waypoint") {
    it.type = MissionItemType::kWaypoint;
    it.p_W.x() = m.Number("north", ic.north, -1e5, 1e5, "m");
    it.p_W.y() = m.Number("east", ic.east, -1e5, 1e5, "m");
    it.p_W.z() = -m.Number("altitude", ic.altitude, 0.0, 3000.0, "m");
    it.has_heading = m.Has("heading_deg");
    if (it.has_heading) it.heading = m.Number("heading_deg", 0.0, -360.0, 360.0, "deg") * kDeg;
    it.speed = m.Number("speed", it.speed, 0.1, 30.0, "m/s");
    it.climb_rate = m.Number("climb_rate", 2.0, 0.05, 5.0, "m/s");
  } else if (type == "forward_backward") {
    it.type = MissionItemType::kForwardBackward;
    it.distance = m.RequiredNumber("distance", 0.1, 1e4, "m");
    it.speed = m.RequiredNumber("speed", 0.1, 30.0, "m/s");
    it.repeat = static_cast<int>(m.Integer("repeat", 1, 1, 1000));
  } else {
    it.type = MissionItemType::kUpDown;
    it.height = m.RequiredNumber("height", 0.1, 1e3, "m");
    it.climb_rate = m.RequiredNumber("climb_rate", 0.05, 5.0, "m/s");
    it.repeat = static_cast<int>(m.Integer("repeat", 1, 1, 1000));
  }
  it.hold = m.Number("hold", 0.0, 0.0, 1e5, "s");
  m.Finish();
  return it;
}

Manoeuvre ReadManoeuvre(common::YamlMap m) {
  Manoeuvre man;
  const std::string type = m.Choice("type", "3211", {"3211", "doublet", "sweep"});
  man.type = type == "3211"      ? ManoeuvreType::k3211
             : type == "doublet" ? ManoeuvreType::kDoublet
                                 : ManoeuvreType::kSweep;
  const std::string ch = m.Choice("channel", "", {"col", "lat", "lon", "ped"});
  ParseChannel(ch, &man.channel);
  // a manoeuvre after the end of a shortened run (--duration) simply does not happen
  man.start = m.RequiredNumber("start", 0.0, 1e6, "s");
  man.amplitude = m.RequiredNumber("amplitude", -0.5, 0.5, "rad");
  if (man.type == ManoeuvreType::kSweep) {
    man.f0 = m.Number("f0", man.f0, 1e-3, 50.0, "Hz");
    man.f1 = m.Number("f1", man.f1, 1e-3, 50.0, "Hz");
    man.duration = m.Number("duration", man.duration, 0.1, 3600.0, "s");
    man.log_sweep = m.Bool("log_sweep", man.log_sweep);
  } else {
    man.unit_time = m.Number("unit_time", man.unit_time, 1e-3, 60.0, "s");
  }
  m.Finish();
  return man;
}

}  // namespace

long Scenario::ticks() const { return std::lround(duration * control_rate); }

bool Scenario::moving_reference() const {
  return setpoints.size() > 1 || !mission.empty() || setpoints[0].v_W.norm() > 0.0;
}

Scenario LoadScenario(const std::string& path, const ScenarioOverrides& overrides) {
  common::Overrides ov = overrides.key_paths;
  if (overrides.seed) ov.values.emplace_back("seed", std::to_string(*overrides.seed));
  if (overrides.duration) ov.values.emplace_back("duration", common::FormatDouble(*overrides.duration));

  common::YamlMap top = common::YamlMap::LoadFile(path, &ov);
  Scenario s;
  s.file = path;
  const long version = top.Integer("format_version", kScenarioFormatVersion, 1, 1000);
  if (version != kScenarioFormatVersion)
    top.Fail("format_version", "this helisim reads format_version " + std::to_string(kScenarioFormatVersion));
  s.name = top.String("name", "unnamed");
  s.seed = static_cast<uint64_t>(top.Integer("seed", 1, 0, std::numeric_limits<long>::max()));
  s.duration = top.RequiredNumber("duration", 0.01, 1e6, "s");
  s.control_rate = top.Number("control_rate", s.control_rate, 1.0, 10000.0, "Hz");
  {
    const double ticks = s.duration * s.control_rate;
    if (std::abs(ticks - std::round(ticks)) > 1e-6 * std::max(1.0, ticks))
      top.Fail("duration", "must be a whole number of control ticks (1/control_rate = " +
                               common::FormatDouble(1.0 / s.control_rate) + " s)");
  }
  const std::string sensor_file = ReadVehicle(top.Map("vehicle"), &s.vehicle, &s.skids);
  ReadEnvironment(top.Map("environment"), &s.environment);
  ReadInitial(top.Map("initial"), &s.initial);
  ReadIntegrator(top.Map("integrator"), &s.integrator);
  ReadWind(top.Map("wind"), &s.wind, &s.gusts);
  ReadController(top.Map("controller"), &s.controller);

  Setpoint first;
  first.p_W = Eigen::Vector3d(s.initial.north, s.initial.east, -s.initial.altitude);
  first.heading = s.initial.heading;
  s.setpoints.push_back(first);
  double last_t = 0.0;
  for (common::YamlMap m : top.MapList("setpoints")) {
    Setpoint sp = ReadSetpoint(m, s.initial);
    if (sp.t0 < last_t)
      m.Fail("t", "set points must be listed in time order (previous t = " + common::FormatDouble(last_t) + " s)");
    last_t = sp.t0;
    if (sp.t0 == 0.0)
      s.setpoints[0] = sp;
    else
      s.setpoints.push_back(sp);
  }
  // reference: and mission: are read only when present (a hover scenario resolves as before)
  if (top.Has("reference")) ReadReference(top.Map("reference"), &s.reference, &s.tracking);
  if (top.Has("mission")) {
    if (s.setpoints.size() > 1) top.Fail("mission", "give either setpoints or a mission, not both");
    common::YamlMap m = top.Map("mission");
    s.mission.start = m.Number("start", 0.0, 0.0, 1e6, "s");
    for (common::YamlMap item : m.MapList("items")) s.mission.items.push_back(ReadMissionItem(item, s.initial));
    if (s.mission.items.empty()) m.Fail("items", "a mission needs at least one item");
    m.Finish();
  }
  for (common::YamlMap m : top.MapList("manoeuvres")) s.manoeuvres.push_back(ReadManoeuvre(m));
  ReadSafety(top.Map("safety"), &s.safety);
  ReadSensors(top.MapOrFile("sensors", sensor_file), s.dt(), &s.sensors);
  for (common::YamlMap m : top.MapList("faults")) s.faults.push_back(ReadFault(m, s.duration));
  ReadWorld(top.Map("world"), &s.world);
  ReadNavigation(top.Map("navigation"), s.sensors, &s.nav_from_truth, &s.navigation);
  if (top.Has("fdi")) ReadFdiSection(top.Map("fdi"), s.dt(), &s.fdi);
  top.Finish();

  for (const auto& [k, v] : ov.values) {
    if (!ov.used.count(k)) throw ScenarioError(path + ": override '" + k + "' names no key of the scenario");
  }
  s.resolved_yaml = top.ResolvedText();
  return s;
}

std::vector<sensors::FaultSpec> LoadFaultsFile(const std::string& path, double duration) {
  common::YamlMap top = common::YamlMap::LoadFile(path);
  if (!top.Has("faults")) top.FailHere("a faults file has one key, faults: (a list in the scenario's faults format)");
  std::vector<sensors::FaultSpec> faults;
  for (common::YamlMap m : top.MapList("faults")) faults.push_back(ReadFault(m, duration));
  top.Finish();
  return faults;
}

}  // namespace helisim::sim
