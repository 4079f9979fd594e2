#pragma once
/// \file
/// The stages of the control tick, in the order sim/loop.h calls them. Each is a small class that
/// owns its component (or references the one it shares) and whose Run reads and writes the tick's
/// signals (sim/signals.h) and, where a stage can end the run or has something to say in
/// events.csv, the run's recorder (sim/outcome.h). A test can build any stage alone and call it on
/// hand-made signals.

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "dynamics/contact.h"
#include "dynamics/trim.h"
#include "dynamics/vehicle.h"
#include "fdi/calibrate.h"
#include "fdi/monitor.h"
#include "sensors/faults.h"
#include "sensors/suite.h"
#include "sim/controller.h"
#include "sim/fdi_outcome.h"
#include "sim/integrator.h"
#include "sim/log.h"
#include "sim/log_schema.h"
#include "sim/manoeuvre.h"
#include "sim/navigation.h"
#include "sim/outcome.h"
#include "sim/plant.h"
#include "sim/reference.h"
#include "sim/signals.h"
#include "sim/wind.h"
#include "sim/world.h"

namespace helisim::sim {

struct Scenario;
struct SafetyLimits;
struct InitialCondition;
struct FdiSection;

/// The truth at t_k the sensors see: the attitude, velocity and Euler angles of the state, and its
/// derivative, auxiliary outputs and contact under the inputs and wind in force (u_prev, wind_prev).
void ObservePlant(HelicopterOde& plant, TickSignals& s);

/// 1. Sense: ObservePlant, then the sensors sample the truth: noise, then faults (with their labels).
class SenseStage {
 public:
  SenseStage(HelicopterOde* plant, const sensors::SensorParams& params, const std::vector<sensors::FaultSpec>& faults,
             double dt, uint64_t seed, const sensors::RangeFinderWorld* world);
  void Run(TickSignals& s);
  const sensors::FaultInjector& injector() const { return injector_; }

 private:
  HelicopterOde* plant_;
  sensors::SensorSuite suite_;
  sensors::FaultInjector injector_;
  const sensors::RangeFinderWorld* world_;
};

/// 2. Navigate: the navigation filter updates on the readings (aligned on the truth at tick 0), or,
/// with navigation.source: truth, the truth passes through. With reconfiguration, a channel the
/// FDI has declared faulty is replaced by the estimate of the observer that never uses it.
class NavigateStage {
 public:
  struct Options {
    bool from_truth = false;
    NavParams params;
    Eigen::Vector3d mag_field_W = Eigen::Vector3d::Zero();  ///< uT, the Earth field the filter expects
    double dt = 0.01;                                       ///< s
    double baro_reference = 0.0;                            ///< m, altitude the baro reads 0 at (the start altitude)
    double sonar_out_of_range_value = -1.0;                 ///< m, the sonar's no-echo output
    /// Reconfiguration: a model on the monitored outputs (its generalized observers stand in for
    /// a declared sensor); null: none.
    const fdi::StateSpaceModel* reconfiguration_model = nullptr;
  };
  explicit NavigateStage(const Options& options);
  void Run(TickSignals& s, RunRecorder& rec);
  /// "gps_pos 2000/2000, gps_vel 2000/2000, ..." accepted of received per sensor ("" from truth).
  std::string UpdateStats() const;

 private:
  Options o_;
  NavigationFilter filter_;
  std::unique_ptr<fdi::GeneralizedObservers> stand_in_;
  std::vector<int> stand_in_out_, stand_in_in_;  // sensors::Channel / control index of each
  Eigen::VectorXd su_, sy_;
  std::array<uint8_t, sensors::kNumChannels> reconfigured_{};
};

/// 3. FDI: the monitor steps on u_prev (the input in force when the samples were taken) and the
/// readings, with the envelope on the navigation estimate (or the truth); an alarm declares its
/// isolated channel; every sample goes to the trace (and to the calibrator, if any).
class FdiStage {
 public:
  FdiStage(const FdiSection& section, double dt, fdi::ThresholdCalibrator* calibrator);
  void Run(TickSignals& s, RunRecorder& rec);
  const fdi::FdiMonitor& monitor() const { return monitor_; }
  const FdiTrace& trace() const { return trace_; }

 private:
  fdi::FdiMonitor monitor_;
  bool envelope_from_truth_;
  fdi::ThresholdCalibrator* calibrator_;
  std::vector<int> out_, in_;  // sensors::Channel / control index of each monitor output / input
  Eigen::VectorXd u_, y_;
  FdiTrace trace_;
};

/// 4. Safety: the limits on the true state (crash, divergence), a non-finite navigation estimate,
/// an interrupt; any of them stops the run. Sets s.integrate for the stages after it.
class SafetyStage {
 public:
  SafetyStage(const SafetyLimits& limits, const InitialCondition& initial, const dynamics::SkidParams& skids,
              const World& world, const std::atomic<bool>* interrupt, long n_ticks);
  void Run(TickSignals& s, RunRecorder& rec);

 private:
  const SafetyLimits& limits_;
  double north0_, east0_;
  const dynamics::SkidParams& skids_;
  const World& world_;
  const std::atomic<bool>* interrupt_;
  long n_ticks_;
};

/// 5. Control: the reference trajectory sampled at t_k (s.ref), the flight controller on the
/// navigation estimate and that reference, plus the manoeuvres' offsets, saturated, give s.u.
class ControlStage {
 public:
  ControlStage(FlightController controller, ReferenceTrajectory reference, std::vector<Manoeuvre> manoeuvres,
               const dynamics::VehicleParams& vehicle, const dynamics::State& design_trim_state);
  void Run(TickSignals& s);
  const FlightController& controller() const { return controller_; }
  const ReferenceTrajectory& reference() const { return reference_; }

 private:
  FlightController controller_;
  ReferenceTrajectory reference_;
  std::vector<Manoeuvre> manoeuvres_;
  const dynamics::VehicleParams& vehicle_;
  Eigen::Vector2d trim_flap_;  // a1, b1 of the design trim
};

/// 6. Wind: the wind model steps to the wind over [t_k, t_k+1) at the vehicle's altitude above the
/// start point's ground, airspeed against the mean air mass and heading; s.wind.
class WindStage {
 public:
  WindStage(const WindParams& params, const std::vector<GustParams>& gusts, uint64_t seed, double dt, double z_ground);
  void Run(TickSignals& s);
  const WindModel& model() const { return wind_; }

 private:
  WindModel wind_;
  double dt_, z_ground_;
};

/// 7. Integrate: from t_k to t_k+1 with s.u and s.wind held; touchdowns and lift-offs located by
/// root finding (a hard touchdown is a crash); an integrator failure stops the run.
class IntegrateStage {
 public:
  IntegrateStage(HelicopterOde* plant, const IntegratorOptions& options, double dt, double max_touchdown_speed);
  void Run(TickSignals& s, RunRecorder& rec);
  IntegratorStats stats() const { return integrator_.stats(); }
  long ticks() const { return ticks_; }

 private:
  HelicopterOde* plant_;
  Integrator integrator_;
  double dt_, max_touchdown_speed_;
  long ticks_ = 0;
};

/// 8. Log: the row of t_k, from the schema, to the sink.
class LogStage {
 public:
  LogStage(const Scenario& scenario, LogSink* sink);
  void Begin() {
    if (sink_) sink_->Begin(schema_.columns());
  }
  void Run(const TickSignals& s) {
    if (!sink_) return;
    schema_.Fill(s, &row_);
    sink_->Row(row_);
  }
  void End() {
    if (sink_) sink_->End();
  }
  const LogSchema& schema() const { return schema_; }

 private:
  LogSchema schema_;
  LogSink* sink_;
  std::vector<double> row_;
};

}  // namespace helisim::sim
