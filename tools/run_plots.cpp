#include "tools/run_plots.h"

#include <cmath>

#include "common/controls.h"
#include "sensors/measurement.h"
#include "sim/log_schema.h"
#include "sim/loop.h"
#include "sim/scenario.h"
#include "tools/plot.h"

namespace helisim::tools {
namespace {

namespace logcol = sim::logcol;

plot::Series Line(const sim::MemoryLog& log, const std::string& col, const std::string& label, double scale = 1.0,
                  plot::Style style = plot::Style::kLine) {
  plot::Series s;
  s.label = label;
  s.x = log.Column(logcol::kTime);
  s.y = log.Column(col);
  if (scale != 1.0)
    for (double& v : s.y) v *= scale;
  s.style = style;
  return s;
}

std::vector<plot::Shade> ManoeuvreShades(const sim::Scenario& sc) {
  std::vector<plot::Shade> shades;
  // one legend entry for all manoeuvre windows; the input plot shows which channel each one drives
  for (const auto& m : sc.manoeuvres)
    shades.push_back({m.start, m.start + m.Length(), shades.empty() ? "manoeuvre" : ""});
  return shades;
}

// The mission: the plan view of the path against the reference and its waypoints, the speed and
// the altitude against their references (runs whose reference moves: the log has ref_* columns).
void WriteMissionPlot(const sim::Scenario& sc, const sim::MemoryLog& log, const std::string& dir,
                      const std::string& tag, const std::vector<plot::Shade>& shades, std::vector<std::string>* paths) {
  if (!log.Has(logcol::kRefPosX)) return;
  const sim::ReferenceTrajectory ref = sim::PlanReference(sc, 0.0);  // horizontal positions only
  plot::Figure f;
  f.title = "Mission: path, speed and altitude against the reference" + tag;
  f.panel_height = 520;
  plot::Panel plan;
  plan.title = "plan view";
  plan.xlabel = "east (m)";
  plan.ylabel = "north (m)";
  plot::Series path;
  path.label = "flown (truth)";
  path.x = log.Column(logcol::kPosY);
  path.y = log.Column(logcol::kPosX);
  plot::Series rp;
  rp.label = "reference";
  rp.x = log.Column(logcol::kRefPosY);
  rp.y = log.Column(logcol::kRefPosX);
  rp.dashed = true;
  plot::Series wp;
  wp.label = "waypoints";
  wp.style = plot::Style::kMarkers;
  wp.x.push_back(sc.initial.east);
  wp.y.push_back(sc.initial.north);
  for (const Eigen::Vector3d& w : ref.waypoints()) {
    wp.x.push_back(w.y());
    wp.y.push_back(w.x());
  }
  plan.series = {path, rp, wp};
  plot::Panel sp;
  sp.title = "horizontal speed over ground";
  sp.xlabel = "t (s)";
  sp.ylabel = "speed (m/s)";
  plot::Series v = Line(log, logcol::kVelX, "flown (truth)");
  plot::Series vr = Line(log, logcol::kRefVelX, "reference");
  const auto &vy = log.Column(logcol::kVelY), &rvy = log.Column(logcol::kRefVelY);
  for (size_t i = 0; i < v.y.size(); ++i) {
    v.y[i] = std::hypot(v.y[i], vy[i]);
    vr.y[i] = std::hypot(vr.y[i], rvy[i]);
  }
  vr.dashed = true;
  sp.series = {v, vr};
  sp.hlines.push_back({sc.fdi.monitor.envelope.max_horizontal_speed, "FDI envelope limit", 3});
  sp.shades = shades;
  plot::Panel alt;
  alt.title = "altitude";
  alt.xlabel = "t (s)";
  alt.ylabel = "-pos_z (m)";
  plot::Series a = Line(log, logcol::kPosZ, "flown (truth)", -1.0);
  plot::Series ar = Line(log, logcol::kRefPosZ, "reference", -1.0);
  ar.dashed = true;
  alt.series = {a, ar};
  alt.shades = shades;
  f.panels = {plan, sp, alt};
  paths->push_back(dir + "/mission.png");
  plot::SavePng(f, paths->back());
}

}  // namespace

std::vector<std::string> WriteRunPlots(const sim::Scenario& sc, const sim::MemoryLog& log, const std::string& dir) {
  std::vector<std::string> paths;
  if (log.rows() == 0) return paths;
  const double deg = 180.0 / M_PI;
  const auto shades = ManoeuvreShades(sc);
  const std::string tag = " - " + sc.name + " (seed " + std::to_string(sc.seed) + ")";

  {
    plot::Figure f;
    f.title = "Control inputs at the rotor" + tag;
    const auto& cols = common::kControlNames;
    const char* names[] = {"collective", "lateral cyclic", "longitudinal cyclic", "tail rotor pitch"};
    for (int i = 0; i < common::kNumControls; ++i) {
      plot::Panel p;
      p.title = names[i];
      p.xlabel = "t (s)";
      p.ylabel = std::string(cols[i]) + " (deg)";
      p.series.push_back(Line(log, cols[i], cols[i], deg, plot::Style::kStep));
      p.series.back().color = i;
      p.shades = shades;
      f.panels.push_back(p);
    }
    paths.push_back(dir + "/inputs.png");
    plot::SavePng(f, paths.back());
  }
  {
    plot::Figure f;
    f.title = "Velocities over ground (world NED)" + tag;
    plot::Panel h;
    h.title = "horizontal";
    h.xlabel = "t (s)";
    h.ylabel = "velocity (m/s)";
    h.series = {Line(log, logcol::kVelX, "vel_x north"), Line(log, logcol::kVelY, "vel_y east")};
    h.shades = shades;
    plot::Panel v;
    v.title = "vertical";
    v.xlabel = "t (s)";
    v.ylabel = "velocity (m/s)";
    v.series = {Line(log, logcol::kVelZ, "vel_z down")};
    v.series[0].color = 2;
    v.shades = shades;
    plot::Panel w;
    w.title = "wind at the vehicle";
    w.xlabel = "t (s)";
    w.ylabel = "air velocity (m/s)";
    w.series = {Line(log, logcol::kWindX, "wind_x north"), Line(log, logcol::kWindY, "wind_y east"),
                Line(log, logcol::kWindZ, "wind_z down")};
    f.panels = {h, v, w};
    paths.push_back(dir + "/velocities.png");
    plot::SavePng(f, paths.back());
  }
  {
    plot::Figure f;
    f.title = "Attitude, rates and flapping" + tag;
    plot::Panel a;
    a.title = "attitude (ZYX Euler)";
    a.xlabel = "t (s)";
    a.ylabel = "angle (deg)";
    a.series = {Line(log, logcol::kRoll, "roll", deg), Line(log, logcol::kPitch, "pitch", deg)};
    a.shades = shades;
    plot::Panel y;
    y.title = "heading";
    y.xlabel = "t (s)";
    y.ylabel = "yaw (deg)";
    y.series = {Line(log, logcol::kYaw, "yaw", deg)};
    y.series[0].color = 2;
    y.shades = shades;
    plot::Panel r;
    r.title = "body rates (FRD)";
    r.xlabel = "t (s)";
    r.ylabel = "rate (deg/s)";
    r.series = {Line(log, logcol::kP, "p", deg), Line(log, logcol::kQ, "q", deg), Line(log, logcol::kR, "r", deg)};
    r.shades = shades;
    plot::Panel fl;
    fl.title = "tip-path-plane flapping";
    fl.xlabel = "t (s)";
    fl.ylabel = "angle (deg)";
    fl.series = {Line(log, logcol::kA1, "a1 longitudinal", deg), Line(log, logcol::kB1, "b1 lateral", deg)};
    fl.shades = shades;
    f.panels = {a, y, r, fl};
    paths.push_back(dir + "/attitude.png");
    plot::SavePng(f, paths.back());
  }
  {
    plot::Figure f;
    f.title = "Position (world NED) and rotor speed" + tag;
    plot::Panel h;
    h.title = "horizontal position";
    h.xlabel = "t (s)";
    h.ylabel = "position (m)";
    h.series = {Line(log, logcol::kPosX, "pos_x north"), Line(log, logcol::kPosY, "pos_y east")};
    h.shades = shades;
    plot::Panel alt;
    alt.title = "altitude";
    alt.xlabel = "t (s)";
    alt.ylabel = "-pos_z (m)";
    alt.series = {Line(log, logcol::kPosZ, "altitude = -pos_z", -1.0)};
    alt.series[0].color = 2;
    alt.shades = shades;
    plot::Panel om;
    om.title = "main rotor speed";
    om.xlabel = "t (s)";
    om.ylabel = "omega (rad/s)";
    om.series = {Line(log, logcol::kOmegaRotor, "omega_rotor")};
    om.series[0].color = 3;
    f.panels = {h, alt, om};
    paths.push_back(dir + "/position.png");
    plot::SavePng(f, paths.back());
  }
  // one figure per sensor group: the reading (as the flight software holds it) against the truth it
  // measures, the fault windows of each channel shaded
  auto fault_shades = [&](const std::string& channel) {
    std::vector<plot::Shade> sh;
    for (const auto& f : sc.faults) {
      for (sensors::Channel c : sensors::ResolveTarget(f.target)) {
        if (sensors::ChannelName(c) != channel) continue;
        const double t_end = log.Column(logcol::kTime).back();  // a run may end early
        if (f.start > t_end) continue;
        const double end = std::min(t_end, f.start + f.duration);
        sh.push_back({f.start, end, sh.empty() ? std::string("fault: ") + sensors::FaultTypeName(f.type) : ""});
      }
    }
    return sh;
  };
  auto sensor_figure = [&](const std::string& title, const std::vector<std::pair<std::string, std::string>>& chans,
                           const std::string& file) {
    plot::Figure f;
    f.title = title + tag;
    for (const auto& [ch, truth] : chans) {
      plot::Panel p;
      p.title = ch;
      p.xlabel = "t (s)";
      const auto channel = sensors::ParseChannel(ch);
      p.ylabel = ch + " (" + (channel ? sensors::ChannelUnit(*channel) : "") + ")";
      p.series.push_back(Line(log, ch, ch + " reading", 1.0, plot::Style::kStep));
      if (!truth.empty()) {
        p.series.push_back(Line(log, truth, "truth (" + truth + ")", 1.0));
        p.series.back().dashed = true;
      }
      p.shades = fault_shades(ch);
      f.panels.push_back(p);
    }
    paths.push_back(dir + "/" + file);
    plot::SavePng(f, paths.back());
  };
  sensor_figure("IMU: gyros and accelerometers (sensor frame)",
                {{"gyro_x", logcol::kP},
                 {"gyro_y", logcol::kQ},
                 {"gyro_z", logcol::kR},
                 {"acc_x", ""},
                 {"acc_y", ""},
                 {"acc_z", ""}},
                "sensors_imu.png");
  sensor_figure("Magnetometer", {{"mag_x", ""}, {"mag_y", ""}, {"mag_z", ""}}, "sensors_mag.png");
  sensor_figure("DGPS antenna (local NED)",
                {{"gps_x", logcol::kPosX},
                 {"gps_y", logcol::kPosY},
                 {"gps_z", logcol::kPosZ},
                 {"gps_vx", logcol::kVelX},
                 {"gps_vy", logcol::kVelY},
                 {"gps_vz", logcol::kVelZ}},
                "sensors_gps.png");
  sensor_figure("Sonar, rotor speed, barometric altitude",
                {{"sonar", ""}, {"rpm", logcol::kOmegaRotor}, {"baro_alt", ""}}, "sensors_other.png");
  {
    plot::Figure f;
    f.title = "Navigation estimate against the truth" + tag;
    const std::pair<const char*, const char*> pairs[] = {
        {logcol::kRoll, logcol::kEstRoll}, {logcol::kPitch, logcol::kEstPitch}, {logcol::kYaw, logcol::kEstYaw},
        {logcol::kPosX, logcol::kEstPosX}, {logcol::kPosY, logcol::kEstPosY},   {logcol::kPosZ, logcol::kEstPosZ}};
    for (const auto& [truth, est] : pairs) {
      plot::Panel p;
      p.title = std::string(est) + " - " + truth;
      p.xlabel = "t (s)";
      const bool angle = std::string(truth).find("pos") == std::string::npos;  // pos_x, pos_y, pos_z
      p.ylabel = angle ? "error (deg)" : "error (m)";
      plot::Series e = Line(log, est, std::string("estimation error"), angle ? deg : 1.0);
      const auto& tr = log.Column(truth);
      for (size_t i = 0; i < e.y.size(); ++i) {
        double d = e.y[i] - (angle ? deg : 1.0) * tr[i];
        if (angle) d = std::remainder(d, 360.0);
        e.y[i] = d;
      }
      p.series.push_back(e);
      p.shades = shades;
      f.panels.push_back(p);
    }
    paths.push_back(dir + "/navigation.png");
    plot::SavePng(f, paths.back());
  }
  WriteMissionPlot(sc, log, dir, tag, shades, &paths);
  return paths;
}

}  // namespace helisim::tools
