#pragma once
/// \file
/// The closed loop: one object that owns the components of a run (the plant and its integrator,
/// the world, sensors and fault injector, navigation, the FDI, the controller and manoeuvres, the
/// wind, the log) and advances one control tick at a time by calling the stages of sim/stages.h
/// in this order, each on the one signals struct of sim/signals.h:
///
///   1. sense      sensors sample the true state x_k (noise, then faults)
///   2. navigate   the navigation filter updates (or the truth passes through)
///   3. fdi        the FDI bank steps on u_{k-1} and these samples
///   4. safety     the limits on x_k; a breach ends the run with its status
///   5. control    the reference at t_k, the controller and the manoeuvres set u_k
///   6. wind       the wind model steps to the wind over [t_k, t_k+1)
///   7. integrate  from t_k to t_{k+1} with u_k and that wind held
///   8. log        row k: t_k, u_{k-1} (the input in force at t_k), x_k, the wind at t_k
///
/// The last tick (t_N = duration), and a tick at which the run stops, do 1-4 and 8 only.
/// A run is a pure function of its Scenario (which holds the seed): no clock, no global state.

#include <atomic>
#include <memory>

#include "dynamics/trim.h"
#include "fdi/calibrate.h"
#include "sim/log.h"
#include "sim/outcome.h"
#include "sim/signals.h"
#include "sim/stages.h"

namespace helisim::sim {

struct Scenario;

/// Wall time spent in each stage of the tick (s), for the bench mode.
struct StageTimes {
  double sensors = 0.0;
  double navigation = 0.0;
  double fdi = 0.0;
  double other = 0.0;  ///< safety, contact and obstacle checks
  double control = 0.0;
  double wind = 0.0;
  double integrate = 0.0;
  double log = 0.0;
};

/// The scenario's reference trajectory: its set-points (or mission) planned from the initial hover;
/// altitudes are above the ground at the start point (z_ground, NED).
ReferenceTrajectory PlanReference(const Scenario& s, double z_ground);

class ClosedLoop {
 public:
  struct Options {
    LogSink* log = nullptr;                          ///< where rows go (none: nothing logged)
    const std::atomic<bool>* interrupt = nullptr;    ///< set asynchronously (Ctrl-C) to end the run
    fdi::ThresholdCalibrator* calibrator = nullptr;  ///< fed every FDI sample (fault-free calibration)
    bool profile = false;                            ///< measure stage times
  };

  /// Sets the run up: the hover trim at the initial point in the mean wind, the controller designed
  /// about hover in still air (and checked stable), the initial state, every component. Throws
  /// SetupError if the trim or the design fails. The scenario must outlive the loop.
  ClosedLoop(const Scenario& scenario, const Options& options);
  ~ClosedLoop();
  ClosedLoop(const ClosedLoop&) = delete;
  ClosedLoop& operator=(const ClosedLoop&) = delete;

  /// One control tick (the stages above, then the state advances). False once the run has ended
  /// (flown to the end or stopped); then Tick() must not be called again.
  bool Tick();
  /// Calls Tick() until the run ends, then Finish().
  void RunToEnd();
  /// Closes the log and completes the recorder (the final status, the fault events, the FDI
  /// outcomes). Called once, after the last Tick().
  void Finish();

  const TickSignals& signals() const { return s_; }
  const RunRecorder& recorder() const { return rec_; }
  const dynamics::TrimResult& trim() const { return trim_; }
  const FlightController& controller() const;
  const ReferenceTrajectory& reference() const { return control_->reference(); }
  const StageTimes& stage_times() const { return times_; }
  /// s of simulated flight so far (the stop's time when it lies after the last tick).
  double duration_flown() const { return duration_flown_; }
  long ticks() const;
  IntegratorStats integrator_stats() const;
  std::string navigation_stats() const;
  const FdiStage* fdi() const { return fdi_.get(); }

 private:
  const Scenario& sc_;
  Options o_;
  long n_ticks_ = 0;
  dynamics::TrimResult trim_;
  std::unique_ptr<World> world_;
  std::unique_ptr<HelicopterOde> plant_;
  std::unique_ptr<SenseStage> sense_;
  std::unique_ptr<NavigateStage> navigate_;
  std::unique_ptr<FdiStage> fdi_;
  std::unique_ptr<SafetyStage> safety_;
  std::unique_ptr<ControlStage> control_;
  std::unique_ptr<WindStage> wind_;
  std::unique_ptr<IntegrateStage> integrate_;
  std::unique_ptr<LogStage> log_;
  TickSignals s_;
  RunRecorder rec_;
  StageTimes times_;
  double duration_flown_ = 0.0;
  bool ended_ = false;
  bool finished_ = false;
};

}  // namespace helisim::sim
