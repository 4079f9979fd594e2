#include "sim/run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

#include "dynamics/linearize.h"
#include "dynamics/rotation.h"
#include "dynamics/vehicle.h"
#include "fdi/monitor.h"
#include "sensors/faults.h"
#include "sensors/suite.h"
#include "sim/errors.h"
#include "sim/fdi_outcome.h"
#include "sim/navigation.h"
#include "sim/start.h"
#include "sim/wind.h"
#include "sim/world.h"

namespace helisim::sim {
namespace {

using dynamics::State;
using Clock = std::chrono::steady_clock;

/// The helicopter as an OdeSystem: controls and wind are held between ticks; the skids touch the
/// terrain (a penalty contact), and the lowest skid's clearance is a root function, so the
/// integrator locates every touchdown and lift-off.
class HelicopterOde final : public OdeSystem {
 public:
  HelicopterOde(const dynamics::VehicleParams& p, const dynamics::Environment& env, const dynamics::SkidParams& skids,
                const dynamics::Terrain& terrain)
      : p_(p), env_(env), skids_(skids), terrain_(terrain) {}
  int size() const override { return dynamics::kNumStates; }
  int Rhs(double t, const double* x, double* xdot) override {
    Eigen::Map<const State> xs(x);
    State d;
    Eval(t, xs, &d, nullptr, nullptr);
    if (!d.allFinite()) return 1;  // recoverable: the integrator retries with a smaller step
    Eigen::Map<State> out(xdot);
    out = d;
    return 0;
  }
  int NumRoots() const override { return 1; }
  int Roots(double, const double* x, double* g) override {
    Eigen::Map<const State> xs(x);
    g[0] = dynamics::LowestSkidClearance(xs, skids_, terrain_);
    return 0;
  }
  /// f(t, x) with the held inputs, the contact wrench, and what the sensors need.
  void Eval(double t, const State& x, State* xdot, dynamics::AuxOutputs* aux, dynamics::ContactResult* contact) {
    dynamics::AuxOutputs a;
    dynamics::Derivatives(t, x, u_, wind_, p_, env_, xdot, &a);
    const dynamics::ContactResult c = dynamics::SkidContact(x, skids_, terrain_);
    if (c.points_in_contact > 0) {
      dynamics::AddExternalWrench(p_, c.force_B, c.moment_B, xdot);
      a.specific_force_B += c.force_B / p_.mass;  // the ground pushes on the accelerometer too
    }
    if (aux) *aux = a;
    if (contact) *contact = c;
  }
  void Hold(const dynamics::Controls& u, const dynamics::Wind& w) {
    u_ = u;
    wind_ = w;
  }

 private:
  const dynamics::VehicleParams& p_;
  const dynamics::Environment& env_;
  const dynamics::SkidParams& skids_;
  const dynamics::Terrain& terrain_;
  dynamics::Controls u_;
  dynamics::Wind wind_;
};

struct Euler {
  double roll, pitch, yaw;
};

Euler EulerOf(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d e = dynamics::EulerZyx(q);
  return {e[0], e[1], e[2]};
}

const Setpoint& ActiveSetpoint(const std::vector<Setpoint>& sps, double t) {
  size_t i = 0;
  while (i + 1 < sps.size() && sps[i + 1].t0 <= t + 1e-9) ++i;
  return sps[i];
}

// Checks the safety limits on the true state. Returns false (and fills status) on a breach.
bool WithinSafety(const Scenario& s, const State& x, const Eigen::Vector3d& v_W, const dynamics::ContactResult& contact,
                  const World& world, RunStatus* status, std::string* reason) {
  char buf[256];
  if (!x.allFinite()) {
    *status = RunStatus::kDiverged;
    *reason = "non-finite state";
    return false;
  }
  std::string why;
  if (dynamics::IsContactCrash(contact, s.skids, &why)) {
    *status = RunStatus::kCrashed;
    std::snprintf(buf, sizeof(buf), "ground impact at %.2f m/s vertical, %.2f m/s horizontal: ", v_W.z(),
                  std::hypot(v_W.x(), v_W.y()));
    *reason = buf + why;
    return false;
  }
  if (world.CollidesWithObstacle(x.segment<3>(dynamics::kPosN), dynamics::AttitudeOf(x).normalized(), CollisionBox{},
                                 &why)) {
    *status = RunStatus::kCrashed;
    *reason = "collision with " + why;
    return false;
  }
  const Euler e = EulerOf(dynamics::AttitudeOf(x).normalized());
  if (std::abs(e.roll) > s.safety.max_tilt || std::abs(e.pitch) > s.safety.max_tilt) {
    *status = RunStatus::kDiverged;
    std::snprintf(buf, sizeof(buf), "attitude beyond limit: roll %.1f deg, pitch %.1f deg (limit %.1f deg)",
                  e.roll * 180 / M_PI, e.pitch * 180 / M_PI, s.safety.max_tilt * 180 / M_PI);
    *reason = buf;
    return false;
  }
  const double rate = x.segment<3>(dynamics::kP).cwiseAbs().maxCoeff();
  if (rate > s.safety.max_rate) {
    *status = RunStatus::kDiverged;
    std::snprintf(buf, sizeof(buf), "body rate %.2f rad/s beyond limit %.2f rad/s", rate, s.safety.max_rate);
    *reason = buf;
    return false;
  }
  if (v_W.norm() > s.safety.max_speed) {
    *status = RunStatus::kDiverged;
    std::snprintf(buf, sizeof(buf), "speed %.1f m/s beyond limit %.1f m/s", v_W.norm(), s.safety.max_speed);
    *reason = buf;
    return false;
  }
  const double dist = std::hypot(x[dynamics::kPosN] - s.initial.north, x[dynamics::kPosE] - s.initial.east);
  if (dist > s.safety.max_distance) {
    *status = RunStatus::kDiverged;
    std::snprintf(buf, sizeof(buf), "%.0f m from the start, beyond limit %.0f m", dist, s.safety.max_distance);
    *reason = buf;
    return false;
  }
  if (x[dynamics::kOmega] < s.safety.min_rotor_speed) {
    *status = RunStatus::kDiverged;
    std::snprintf(buf, sizeof(buf), "rotor speed %.1f rad/s below limit %.1f rad/s", x[dynamics::kOmega],
                  s.safety.min_rotor_speed);
    *reason = buf;
    return false;
  }
  return true;
}

class StageTimer {
 public:
  explicit StageTimer(bool on) : on_(on) {
    if (on_) last_ = Clock::now();
  }
  void Lap(double* acc) {
    if (!on_) return;
    const auto now = Clock::now();
    *acc += std::chrono::duration<double>(now - last_).count();
    last_ = now;
  }

 private:
  bool on_;
  Clock::time_point last_;
};

}  // namespace

std::string RunStatusName(RunStatus status) {
  switch (status) {
    case RunStatus::kCompleted:
      return "completed";
    case RunStatus::kCrashed:
      return "crashed";
    case RunStatus::kDiverged:
      return "diverged";
    case RunStatus::kIntegratorFailure:
      return "integrator_failure";
    case RunStatus::kInterrupted:
      return "interrupted";
  }
  return "unknown";
}

std::vector<LogColumn> LogColumnsFor(const Scenario& s) {
  std::vector<LogColumn> cols = LogColumns();
  for (int i = 0; i < sensors::kNumChannels; ++i) {
    const auto c = static_cast<sensors::Channel>(i);
    cols.push_back(
        {sensors::ChannelName(c), sensors::ChannelUnit(c), "sensor reading held by the flight software at t"});
  }
  for (sensors::Group g : {sensors::kGroupGps, sensors::kGroupMag, sensors::kGroupBaro, sensors::kGroupSonar})
    cols.push_back({std::string(sensors::GroupName(g)) + "_new", "0/1", "a fresh sample arrived at t"});
  const char* est[] = {"est_roll",  "est_pitch", "est_yaw",   "est_vel_x", "est_vel_y",
                       "est_vel_z", "est_pos_x", "est_pos_y", "est_pos_z"};
  const char* est_units[] = {"rad", "rad", "rad", "m/s", "m/s", "m/s", "m", "m", "m"};
  for (int i = 0; i < 9; ++i)
    cols.push_back({est[i], est_units[i], "navigation estimate at t (what the controller used)"});
  for (int c : FaultyChannels(s))
    cols.push_back({std::string("fault_") + sensors::ChannelName(static_cast<sensors::Channel>(c)), "0/1",
                    "1 where a fault is active on the channel at t"});
  if (s.fdi.enabled)
    AppendFdiLogColumns(fdi::ResidualChannels(s.fdi.bank, s.fdi.monitor),
                        s.fdi.monitor.detector.type != fdi::DetectorType::kThreshold, &cols);
  return cols;
}

std::vector<int> FaultyChannels(const Scenario& s) { return FaultyChannels(s.faults); }

std::vector<int> FaultyChannels(const std::vector<sensors::FaultSpec>& faults) {
  std::vector<bool> any(sensors::kNumChannels, false);
  for (const auto& f : faults)
    for (sensors::Channel c : sensors::ResolveTarget(f.target)) any[c] = true;
  std::vector<int> out;
  for (int i = 0; i < sensors::kNumChannels; ++i)
    if (any[i]) out.push_back(i);
  return out;
}

RunResult Run(const Scenario& s, const RunOptions& options) {
  RunResult result;
  const double dt = s.dt();
  const long n_ticks = s.ticks();

  World world(s.world);
  WindModel wind(s.wind, s.gusts, DeriveSeed(s.seed, "wind"));
  sensors::SensorSuite suite(s.sensors, dt, s.seed);
  sensors::FaultInjector injector(s.faults, dt, s.seed);

  // Trim in hover at the initial point (the altitude is above the terrain there), in the mean wind;
  // the initial state there, or resting on the skids.
  const dynamics::HoverStart start = HoverStartOf(s, world, wind);
  const double z_ground = start.z_ground_W;
  dynamics::HoverPoint hover;
  try {
    hover = dynamics::HoverOperatingPoint(start, s.vehicle, s.environment);
  } catch (const dynamics::TrimError& e) {
    throw SetupError(std::string("hover trim failed: ") + e.what());
  }
  result.trim = hover.trim;
  // The controller is designed about trim in still air at heading 0 (it works in the heading frame).
  dynamics::TrimRequest design_req;
  design_req.altitude = s.initial.altitude;
  dynamics::TrimResult design_trim;
  try {
    design_trim = dynamics::Trim(design_req, s.vehicle, s.environment);
  } catch (const dynamics::TrimError& e) {
    throw SetupError(std::string("hover trim for controller design failed: ") + e.what());
  }
  const dynamics::LinearModel lin =
      dynamics::Linearize(design_trim.x, design_trim.u, dynamics::Wind{}, s.vehicle, s.environment);
  HoverController controller(s.controller, design_trim, lin, s.vehicle, dt);
  result.controller_spectral_radius = controller.closed_loop_spectral_radius();
  result.controller_min_damping = controller.closed_loop_min_damping();

  State x = hover.x0;
  std::vector<Setpoint> setpoints = s.setpoints;
  for (auto& sp : setpoints) sp.p_W.z() += z_ground;  // set-point altitudes are above the local ground

  HelicopterOde ode(s.vehicle, s.environment, s.skids, world);
  Integrator integrator(&ode, s.integrator);

  NavigationFilter nav_filter(s.navigation, sensors::EarthField_W(s.sensors.mag), dt);
  const double baro_reference = -x[dynamics::kPosD];  // the baro is zeroed at the start altitude

  // 3. the FDI monitor and, with reconfiguration, the observers that stand in for a declared sensor
  std::unique_ptr<fdi::FdiMonitor> monitor;
  std::vector<int> fdi_out;  // sensors::Channel of each monitor output
  std::vector<int> fdi_in;   // 0 col, 1 lat, 2 lon, 3 ped of each monitor input
  std::unique_ptr<fdi::GeneralizedObservers> stand_in;
  std::vector<int> stand_in_out, stand_in_in;
  std::vector<char> declared(sensors::kNumChannels, 0);  // a channel the FDI declared faulty
  std::vector<char> reconfigured(sensors::kNumChannels, 0);
  auto control_index = [](const std::string& name) {
    static const char* kNames[] = {"u_col", "u_lat", "u_lon", "u_ped"};
    for (int i = 0; i < 4; ++i)
      if (name == kNames[i]) return i;
    throw SetupError("FDI model input '" + name + "' is not a control of the simulator");
  };
  auto channel_index = [](const std::string& name) {
    const auto c = sensors::ParseChannel(name);
    if (!c) throw SetupError("FDI model output '" + name + "' is not a sensor channel of the simulator");
    return static_cast<int>(*c);
  };
  if (s.fdi.enabled) {
    monitor = std::make_unique<fdi::FdiMonitor>(s.fdi.bank, s.fdi.monitor, dt);
    for (const auto& n : monitor->output_names()) fdi_out.push_back(channel_index(n));
    for (const auto& n : monitor->input_names()) fdi_in.push_back(control_index(n));
    if (options.calibrator) {
      if (options.calibrator->channels() != monitor->residual_channels())
        throw SetupError("the threshold calibrator's channels differ from the monitor's residual channels");
      options.calibrator->BeginRun();
    }
    if (s.fdi.reconfigure) {
      const fdi::StateSpaceModel& full = s.fdi.reconfiguration_model;
      if (std::abs(full.dt - dt) > 1e-9 * dt)
        throw SetupError("the reconfiguration model's dt (" + common::FormatDouble(full.dt) +
                         " s) must be the control tick (" + common::FormatDouble(dt) + " s)");
      stand_in = std::make_unique<fdi::GeneralizedObservers>(full);
      for (const auto& n : full.outputs) stand_in_out.push_back(channel_index(n));
      for (const auto& n : full.inputs) stand_in_in.push_back(control_index(n));
    }
  }
  // the monitor's and the stand-in observers' inputs and outputs, gathered every tick
  Eigen::VectorXd mu(static_cast<Eigen::Index>(fdi_in.size())), my(static_cast<Eigen::Index>(fdi_out.size()));
  Eigen::VectorXd su(static_cast<Eigen::Index>(stand_in_in.size())), sy(static_cast<Eigen::Index>(stand_in_out.size()));
  FdiTrace fdi_trace;  // per tick alarms, statistics and labels, for the outcomes
  const bool fdi_statistic_columns = s.fdi.monitor.detector.type != fdi::DetectorType::kThreshold;

  const std::vector<LogColumn> columns = LogColumnsFor(s);
  const std::vector<int> faulty = FaultyChannels(s);
  std::vector<double> row(columns.size());
  if (options.log) options.log->Begin(columns);

  dynamics::Controls u_prev = dynamics::Saturate(result.trim.u, s.vehicle);  // in force before t_0
  dynamics::Wind wind_prev = wind.Current(0.0);
  const auto wall0 = Clock::now();
  bool stopped = false;
  bool in_contact = dynamics::LowestSkidClearance(x, s.skids, world) <= 0.0;
  std::array<uint8_t, sensors::kNumChannels> labels{};

  for (long k = 0; k <= n_ticks && !stopped; ++k) {
    StageTimer timer(options.profile);
    const double t = static_cast<double>(k) * dt;
    const Eigen::Quaterniond q_WB = dynamics::AttitudeOf(x).normalized();
    const Eigen::Vector3d v_W = q_WB * Eigen::Vector3d(x[dynamics::kVelU], x[dynamics::kVelV], x[dynamics::kVelW]);
    const Euler euler = EulerOf(q_WB);  // for the wind's axes and the log

    // the truth the sensors see: the state and its derivative under the input in force at t_k
    ode.Hold(u_prev, wind_prev);
    State xdot;
    dynamics::AuxOutputs aux;
    dynamics::ContactResult contact;
    ode.Eval(t, x, &xdot, &aux, &contact);
    sensors::TruthSample truth;
    truth.tick = k;
    truth.t = t;
    truth.p_W = x.segment<3>(dynamics::kPosN);
    truth.v_W = v_W;
    truth.q_WB = q_WB;
    truth.w_B = x.segment<3>(dynamics::kP);
    truth.dw_B = xdot.segment<3>(dynamics::kP);
    truth.f_B = aux.specific_force_B;
    truth.omega_rotor = x[dynamics::kOmega];

    // 1. sensors sample the true state: noise, then faults
    sensors::Readings rd = suite.Sample(truth, &world);
    injector.Apply(k, t, &rd, &labels);
    timer.Lap(&result.stage.sensors);

    // 2. the navigation filter updates (or the truth is passed through, for comparison). With
    // reconfiguration, a channel the FDI has declared faulty is replaced by the estimate of the
    // observer that never uses it (the virtual sensor).
    auto control_value = [](const dynamics::Controls& u, int i) {
      return i == 0 ? u.col : i == 1 ? u.lat : i == 2 ? u.lon : u.ped;
    };
    sensors::Readings rd_nav = rd;
    if (stand_in) {
      for (size_t i = 0; i < stand_in_in.size(); ++i)
        su[static_cast<Eigen::Index>(i)] = control_value(u_prev, stand_in_in[i]);
      for (size_t j = 0; j < stand_in_out.size(); ++j) sy[static_cast<Eigen::Index>(j)] = rd.value[stand_in_out[j]];
      if (su.allFinite() && sy.allFinite()) {
        stand_in->Step(su, sy);
        for (size_t j = 0; j < stand_in_out.size(); ++j) {
          const int c = stand_in_out[j];
          if (!declared[c]) continue;
          rd_nav.value[c] = stand_in->Prediction(static_cast<int>(j))[static_cast<Eigen::Index>(j)];
          if (!reconfigured[c]) {
            reconfigured[c] = 1;
            result.events.push_back(
                {t, "reconfiguration", sensors::ChannelName(static_cast<sensors::Channel>(c)),
                 "the navigation filter takes the observer estimate that does not use this sensor"});
          }
        }
      }
    }
    NavEstimate nav;
    if (s.nav_from_truth) {
      nav.p_W = truth.p_W;
      nav.v_W = v_W;
      nav.q_WB = q_WB;
      nav.w_B = truth.w_B;
    } else {
      if (k == 0) {
        NavEstimate init;
        init.p_W = truth.p_W;
        init.v_W = v_W;
        init.q_WB = q_WB;
        init.w_B = truth.w_B;
        nav_filter.Initialize(init);  // aligned at the start (alignment itself is not simulated)
      }
      NavInputs in;
      in.t = t;
      in.gyro_B =
          Eigen::Vector3d(rd_nav.value[sensors::kGyroX], rd_nav.value[sensors::kGyroY], rd_nav.value[sensors::kGyroZ]);
      in.acc_B =
          Eigen::Vector3d(rd_nav.value[sensors::kAccX], rd_nav.value[sensors::kAccY], rd_nav.value[sensors::kAccZ]);
      in.gps_new = rd_nav.fresh[sensors::kGroupGps];
      in.gps_p_W =
          Eigen::Vector3d(rd_nav.value[sensors::kGpsX], rd_nav.value[sensors::kGpsY], rd_nav.value[sensors::kGpsZ]);
      in.gps_v_W =
          Eigen::Vector3d(rd_nav.value[sensors::kGpsVx], rd_nav.value[sensors::kGpsVy], rd_nav.value[sensors::kGpsVz]);
      in.mag_new = rd_nav.fresh[sensors::kGroupMag];
      in.mag_B =
          Eigen::Vector3d(rd_nav.value[sensors::kMagX], rd_nav.value[sensors::kMagY], rd_nav.value[sensors::kMagZ]);
      in.baro_new = rd_nav.fresh[sensors::kGroupBaro];
      in.baro_alt = rd_nav.value[sensors::kBaroAlt] + baro_reference;
      in.sonar_new = rd_nav.fresh[sensors::kGroupSonar];
      in.sonar_range = rd_nav.value[sensors::kSonar];
      in.sonar_valid = rd_nav.value[sensors::kSonar] != s.sensors.sonar.out_of_range_value;
      try {
        nav = k == 0 ? nav_filter.estimate() : nav_filter.Update(in);
      } catch (const NavError& e) {
        // non-finite sensor values (a fault of absurd size): the estimate is lost, the run diverges
        nav.p_W = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
      }
    }
    timer.Lap(&result.stage.navigation);

    // 3. the FDI bank steps on u_{k-1} (the input in force when the samples were taken) and y_k
    if (monitor) {
      for (size_t i = 0; i < fdi_in.size(); ++i) mu[static_cast<Eigen::Index>(i)] = control_value(u_prev, fdi_in[i]);
      for (size_t j = 0; j < fdi_out.size(); ++j) my[static_cast<Eigen::Index>(j)] = rd.value[fdi_out[j]];
      const bool nav_ok = nav.v_W.allFinite() && nav.q_WB.coeffs().allFinite();
      const Eigen::Vector3d v_env = s.fdi.envelope_from_truth || !nav_ok ? v_W : nav.v_W;
      const Euler e_env = s.fdi.envelope_from_truth || !nav_ok ? euler : EulerOf(nav.q_WB.normalized());
      const fdi::EnvelopeSample env = fdi::MakeEnvelopeSample(v_env.x(), v_env.y(), v_env.z(), e_env.pitch, e_env.roll);
      if (mu.allFinite() && my.allFinite()) {
        monitor->Step(mu, my, env);
        if (options.calibrator) options.calibrator->Add(monitor->persistent_statistic(), monitor->residual());
        for (auto& ev : monitor->TakeEvents()) result.events.push_back({t, ev.kind, ev.channel, ev.detail});
        for (size_t r = 0; r < monitor->residual_channels().size(); ++r) {
          const int o = monitor->isolated_output()[r];
          if (monitor->alarm()[r] == fdi::AlarmLevel::kAlarm && o >= 0) declared[fdi_out[static_cast<size_t>(o)]] = 1;
        }
        fdi_trace.Record(*monitor, labels);
      }
    }
    timer.Lap(&result.stage.fdi);

    // 4. safety limits and the end of the run
    bool integrate = k < n_ticks;
    const bool nav_finite =
        nav.p_W.allFinite() && nav.v_W.allFinite() && nav.q_WB.coeffs().allFinite() && nav.w_B.allFinite();
    if (!nav_finite) {
      result.status = RunStatus::kDiverged;
      result.status_reason = "the navigation estimate is not finite (a sensor fault drove the filter out of range)";
      result.status_time = t;
      integrate = false;
      stopped = true;
    } else if (!WithinSafety(s, x, v_W, contact, world, &result.status, &result.status_reason)) {
      result.status_time = t;
      integrate = false;
      stopped = true;
    } else if (options.stop && options.stop->load(std::memory_order_relaxed)) {
      result.status = RunStatus::kInterrupted;
      result.status_reason = "interrupted by the user";
      result.status_time = t;
      integrate = false;
      stopped = true;
    }
    timer.Lap(&result.stage.other);

    dynamics::Controls u = u_prev;
    dynamics::Wind wind_now = wind_prev;
    if (integrate) {
      // 5. controller + manoeuvres; wind over [t_k, t_k+1)
      if (k == 0) {
        const Eigen::Vector2d flap_err(x[dynamics::kA1] - design_trim.x[dynamics::kA1],
                                       x[dynamics::kB1] - design_trim.x[dynamics::kB1]);
        controller.Initialize(t, nav, ActiveSetpoint(setpoints, t), u_prev, flap_err);
      }
      const dynamics::Controls u_ctrl = controller.Update(t, nav, ActiveSetpoint(setpoints, t));
      const dynamics::Controls man = ManoeuvreOffsets(s.manoeuvres, t);
      u.col = u_ctrl.col + man.col;
      u.lat = u_ctrl.lat + man.lat;
      u.lon = u_ctrl.lon + man.lon;
      u.ped = u_ctrl.ped + man.ped;
      u = dynamics::Saturate(u, s.vehicle);
      timer.Lap(&result.stage.control);
      const Eigen::Vector3d v_air = v_W - wind.MeanWind_W();  // relative to the mean air mass
      wind.Step(dt, -x[dynamics::kPosD] + z_ground, v_air.norm(), euler.yaw);
      wind_now = wind.Current(t);
      timer.Lap(&result.stage.wind);
    }

    // 6. integrate to t_{k+1} with u and the wind held; touchdowns located by root finding
    State x_next = x;
    if (integrate) {
      ode.Hold(u, wind_now);
      integrator.Restart(t, x.data());
      const AdvanceResult adv = integrator.AdvanceTo(static_cast<double>(k + 1) * dt, x_next.data());
      if (!adv.ok) {
        result.status = RunStatus::kIntegratorFailure;
        result.status_reason = "integrator failed between " + common::FormatDouble(t) + " s and " +
                               common::FormatDouble(static_cast<double>(k + 1) * dt) + " s: " + adv.message;
        result.status_time = t;
        stopped = true;
        integrate = false;
      } else {
        for (size_t r = 0; r < adv.root_times.size(); ++r) {
          // the clearance decreasing through zero is a touchdown, increasing a lift-off
          if (adv.root_directions[r] == 0) continue;
          in_contact = adv.root_directions[r] < 0;
          const State xr = Eigen::Map<const State>(adv.root_states[r].data());
          char buf[96];
          if (in_contact) {
            // the sink rate at the root itself (at the next tick the contact has already braked it)
            const double v_td = dynamics::TouchdownSpeed(xr, s.skids, world);
            std::snprintf(buf, sizeof(buf), "sink rate %.3f m/s", v_td);
            result.events.push_back({adv.root_times[r], "touchdown", "", buf});
            if (v_td > s.skids.max_touchdown_speed && !stopped) {
              result.status = RunStatus::kCrashed;
              std::snprintf(buf, sizeof(buf), "hard touchdown at %.2f m/s (limit %.2f m/s)", v_td,
                            s.skids.max_touchdown_speed);
              result.status_reason = buf;
              result.status_time = adv.root_times[r];
              stopped = true;
            }
          } else {
            result.events.push_back({adv.root_times[r], "liftoff", "", ""});
          }
        }
        // keep the quaternion on the unit sphere (the integrator restarts at the next tick anyway)
        const double qn = x_next.segment<4>(dynamics::kQw).norm();
        x_next.segment<4>(dynamics::kQw) /= qn;
        ++result.ticks;
      }
      timer.Lap(&result.stage.integrate);
    }

    // 7. the row for t_k
    if (options.log) {
      const Euler& e = euler;
      size_t i = 0;
      row[i++] = t;
      row[i++] = u_prev.col;
      row[i++] = u_prev.lat;
      row[i++] = u_prev.lon;
      row[i++] = u_prev.ped;
      for (int j = 0; j < 3; ++j) row[i++] = x[dynamics::kPosN + j];
      for (int j = 0; j < 3; ++j) row[i++] = v_W[j];
      row[i++] = e.roll;
      row[i++] = e.pitch;
      row[i++] = e.yaw;
      for (int j = 0; j < 3; ++j) row[i++] = x[dynamics::kP + j];
      row[i++] = x[dynamics::kA1];
      row[i++] = x[dynamics::kB1];
      row[i++] = x[dynamics::kOmega];
      for (int j = 0; j < 3; ++j) row[i++] = wind_prev.v_W[j];
      for (int c = 0; c < sensors::kNumChannels; ++c) row[i++] = rd.value[c];
      for (sensors::Group g : {sensors::kGroupGps, sensors::kGroupMag, sensors::kGroupBaro, sensors::kGroupSonar})
        row[i++] = rd.fresh[g] ? 1.0 : 0.0;
      const Euler en = EulerOf(nav.q_WB.normalized());
      row[i++] = en.roll;
      row[i++] = en.pitch;
      row[i++] = en.yaw;
      for (int j = 0; j < 3; ++j) row[i++] = nav.v_W[j];
      for (int j = 0; j < 3; ++j) row[i++] = nav.p_W[j];
      for (int c : faulty) row[i++] = labels[c];
      if (monitor) WriteFdiLogValues(*monitor, fdi_statistic_columns, &row, &i);
      options.log->Row(row);
      timer.Lap(&result.stage.log);
    }

    result.duration_flown = stopped && result.status_time > t ? result.status_time : t;
    if (integrate) {
      x = x_next;
      u_prev = u;
      wind_prev = wind_now;
    }
  }
  if (result.status == RunStatus::kCompleted) {
    result.status_time = result.duration_flown;
    result.status_reason = "flew the whole scenario";
  }
  if (options.log) options.log->End();
  result.wall_s = std::chrono::duration<double>(Clock::now() - wall0).count();
  result.integrator = integrator.stats();
  for (const auto& e : injector.events()) result.events.push_back({e.t, e.kind, e.channel, e.detail});
  if (monitor) {
    if (options.calibrator) options.calibrator->EndRun();
    result.fdi = true;
    fdi_trace.Outcomes(s.faults, 0.0, dt, result.duration_flown, &result.faults, &result.false_alarms);
  }
  std::stable_sort(result.events.begin(), result.events.end(),
                   [](const RunEvent& a, const RunEvent& b) { return a.t < b.t; });
  result.events.push_back(
      {result.status_time, "status", "", RunStatusName(result.status) + ": " + result.status_reason});
  if (!s.nav_from_truth) {
    const char* names[] = {"gps_pos", "gps_vel", "mag", "baro", "sonar"};
    for (int i = 0; i < static_cast<int>(NavSensor::kCount); ++i) {
      const auto sn = static_cast<NavSensor>(i);
      result.nav_stats += std::string(i ? ", " : "") + names[i] + " " + std::to_string(nav_filter.accepted(sn)) + "/" +
                          std::to_string(nav_filter.accepted(sn) + nav_filter.rejected(sn));
    }
  }
  return result;
}

}  // namespace helisim::sim
