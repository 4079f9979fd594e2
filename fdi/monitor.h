#pragma once
/// \file
/// The FDI monitor: a bank of observers, their residuals, the detectors and the identification
/// envelope, stepped one sample at a time on any input/output stream (a simulated loop or a recorded
/// flight log). Eigen only.
///
/// One sample k (time t_k = k * sample_dt from the first Step):
///   1. every observer whose period divides this sample (model.dt = n * sample_dt, k % n == 0) forms its
///      one-step prediction y^[k | k-1] and then takes u[k] (the input in force when y[k] was taken)
///      and y[k] into its state;
///   2. each residual (seed paper eq. 4.1) R_k = sum_i m_i (c_i - c^_i)^2 over its outputs, optionally
///      smoothed by a moving average of `smoothing` samples;
///   3. its detector turns R_k into a statistic s_k (threshold: s = R; CUSUM and GLR on the
///      standardized z = (R - mean) / stddev), and the persistent statistic
///      s~_k = min(s_{k-P+1}, ..., s_k) (P = persistence): a detection is s~_k > threshold;
///   4. the envelope logic: a detection inside the identification envelope raises an alarm (level 2);
///      outside it only a warning (level 1), which is confirmed (level 2, event "fdi_confirmation")
///      if the detection still holds at the first sample back inside, or withdrawn
///      ("fdi_warning_cleared") if it ends before; an alarm clears ("fdi_clear") once s~ stayed at or
///      below the threshold for clear_s seconds (then the detector restarts from zero).
/// Nothing is declared before warmup_s (the observers start at x = 0).
///
/// The flight-software face (PX4 EKF2's habit): Step() returns a StepStatus and counts it, never
/// throws, allocates nothing and makes no text; events are numbers (MonitorEvent) kept in a ring
/// reserved at construction, turned into text (EventKindName, EventChannel, EventDetail) only where
/// they are written. Only the constructor throws (a configuration is an input).
///
/// Details the steps above leave open (decided here):
/// - A residual (its smoothing, detector and persistence) advances only at the samples where one of
///   the observers it uses stepped, and holds its values in between; `smoothing` and P count residual
///   samples. Each term uses the error y - y^ formed when its observer last stepped.
/// - The detectors start at the first sample after the warm-up (samples k with k * sample_dt <
///   warmup_s): statistic() and persistent_statistic() are NaN before; residual() is reported from
///   the first update (an increment collapse residual's from its third: it needs two differences).
///   s~ is NaN until P statistics have been seen (after the warm-up and after every restart). A
///   smoothed residual starts its detector only once its window is full (a GPS .flat residual of
///   30 samples at 10 Hz: 3 s, plus the two samples its second differences need), since an average
///   over fewer samples is not the statistic its threshold holds for.
/// - Envelope: a limit is violated when the value exceeds it (value == limit is inside); the vehicle
///   is taken to be inside before the first sample (so an outside first sample gives envelope_exit at
///   sample 0); with the envelope enabled a non-finite EnvelopeSample field rejects the sample
///   (StepStatus::kRejectedNonFiniteEnvelope), as a non-finite u or y does.
/// - Clearing: the alarm clears at the sample where s~ has been at or below the threshold for
///   ceil(clear_s / sample_dt) consecutive samples (clear_s = 0: at the first such sample).
/// - A threshold of +inf is accepted (never declares): the second pass of a CUSUM/GLR calibration,
///   which needs the mean and stddev of R from a first pass.
/// - kDedicated also accepts multi-output models, provided every output is produced by exactly one
///   model; a residual may weigh outputs of several models.
/// - kGlobal: the residual channel is "global" unless config.residuals names one (exactly one spec;
///   outputs empty means all; no weights); without an innovation_covariance S is diagonal,
///   S_jj = 1 / (DefaultWeight scale_j^2).
/// - kGeneralized: residual channels must be output names; a spec's outputs default to all but its
///   channel and may not include it; default weights are DefaultWeight of the full model; the alarm
///   logic runs on the declaration (every other residual detects, this one does not); an alarm's
///   clearing restarts every residual's detector; prediction() of output j is observer j's (the
///   virtual sensor).
///
/// Structures (MonitorConfig::structure):
/// - kDedicated (the seed paper's Figure 2): one model per output, each driven by all inputs and its
///   own output; residual j sees only sensor j, so several simultaneous faults are isolated.
/// - kGlobal: one model on all outputs; one residual, the innovation chi-square e' S^-1 e (S the
///   model's innovation covariance); it detects, and names the output with the largest normalized
///   error e_j^2 / S_jj as the faulty channel.
/// - kGeneralized: from one model on all outputs, q observers, observer j on every output but j (its
///   gain the Kalman gain of the model's innovation form without output j); residual j weighs the
///   outputs observer j uses; channel j is declared when every residual but j's detects and j's does
///   not (one fault at a time).

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "fdi/errors.h"
#include "fdi/kinematic_params.h"
#include "fdi/model.h"

namespace helisim::fdi {

/// A monitor configuration is inconsistent with its bank (unknown output in a residual, a missing
/// threshold, a model period that is not a whole number of samples, ...).
struct MonitorConfigError : InputError {
  using InputError::InputError;
};

enum class BankStructure { kDedicated, kGlobal, kGeneralized };
enum class DetectorType { kThreshold, kCusum, kGlr };

/// "dedicated" | "global" | "generalized"; "threshold" | "cusum" | "glr". Parse* throw
/// MonitorConfigError for an unknown name.
std::string BankStructureName(BankStructure s);
BankStructure ParseBankStructure(const std::string& name);
std::string DetectorTypeName(DetectorType t);
DetectorType ParseDetectorType(const std::string& name);

struct DetectorParams {
  DetectorType type = DetectorType::kThreshold;
  int persistence = 1;       ///< P >= 1: consecutive samples the statistic must exceed the threshold
  double cusum_drift = 0.5;  ///< k of the two-sided Page CUSUM (standardized units)
  int glr_window = 50;       ///< M >= 1: GLR window (samples)
};

/// What a collapse residual averages before it inverts it.
enum class CollapseSignal : uint8_t {
  /// sum_i m_i (c_i,k - 2 c_i,k-1 + c_i,k-2)^2 / 6: the second differences of the sensor's own
  /// readings at the residual's updates, weighted like eq. 4.1 (the / 6 makes a white error's
  /// second differences weigh like the error). They cancel what the sensor follows at a constant
  /// rate (a drifting GPS position), leaving its noise floor, which a live sensor never falls
  /// below: a stuck one gives exactly 0, a factor f scales the energy by f^2. It needs no model, so
  /// it works where the observer is a weak predictor (a turbulence-dominated accelerometer, a
  /// hovering GPS).
  kIncrement,
  /// R_k itself (eq. 4.1): the observer's prediction error collapses when it follows a frozen sensor.
  kPredictionError,
};
/// "increment" | "error", and back (MonitorConfigError for an unknown name).
std::string CollapseSignalName(CollapseSignal s);
CollapseSignal ParseCollapseSignal(const std::string& name);

/// One residual (eq. 4.1). Its name is the channel it isolates (alarm_<channel> in a log).
struct ResidualSpec {
  std::string channel;
  std::vector<std::string> outputs;  ///< the outputs c_i it weighs; empty: {channel}
  std::vector<double> weights;       ///< m_i, one per output; empty: DefaultWeight of each
  int smoothing = 1;                 ///< moving-average window (samples of this residual), >= 1
  /// The frozen-sensor signature: R_k is replaced by 1 / (moving average over `smoothing` samples
  /// of the energy `collapse_of` names), so that a detection means that energy collapsed. A sensor
  /// stuck at its last value, or scaled down, loses its own noise; and it is predicted too well by
  /// its own observer (which follows its sensor). Name such a residual "<channel>.flat"; it isolates
  /// its outputs.
  bool collapse = false;
  /// What a collapse residual averages. kIncrement takes the second differences at the residual's
  /// updates, i.e. at the rate of its fastest observer: give it outputs of one rate (a slower
  /// output held between its samples would add zeros).
  CollapseSignal collapse_of = CollapseSignal::kIncrement;
  /// A kinematic parity residual (fdi/kinematic.h) when kinematic.relation is not kNone: R_k is
  /// KinematicParity's D^2 of the relation's inputs, `outputs` in the relation's order (sensor
  /// channels; those no model of the bank produces are added to the monitor's outputs, after the
  /// bank's, in first-seen order), no weights. It advances at the steps of the observer of `clock`
  /// (an output of the bank: its sensor's rate) and isolates outputs[kinematic.component]
  /// (outputs[3 + component] with kinematic.gyro). Name it "<channel>.kin".
  KinematicParams kinematic;
  std::string clock;
};

/// Threshold of one residual's detector, and the standardization CUSUM and GLR use.
struct ChannelThreshold {
  std::string channel;
  double threshold = 0.0;  ///< on the persistent statistic s~ (> 0)
  double mean = 0.0;       ///< mean of R on fault-free data (CUSUM, GLR)
  double stddev = 1.0;     ///< standard deviation of R on fault-free data (> 0; CUSUM, GLR)
  /// A collapse residual's threshold holds only for the signal it was calibrated on; the monitor
  /// refuses a mismatch. nullopt: not stated (no check).
  std::optional<CollapseSignal> collapse_of;
};

/// The identification envelope (seed paper section 4.2). Limits on the navigation estimate.
struct EnvelopeLimits {
  bool enabled = true;
  double max_horizontal_speed = 10.0;                        ///< m/s, |v_xy| in the world frame
  double max_vertical_speed = 2.0;                           ///< m/s, |v_z| in the world frame
  double max_pitch = 20.0 * 3.14159265358979323846 / 180.0;  ///< rad, |pitch|
  double max_roll = 10.0 * 3.14159265358979323846 / 180.0;   ///< rad, |roll|
};

/// Where the vehicle is with respect to the envelope at one sample.
struct EnvelopeSample {
  double horizontal_speed = 0.0;  ///< m/s
  double vertical_speed = 0.0;    ///< m/s (sign ignored)
  double pitch = 0.0;             ///< rad (sign ignored)
  double roll = 0.0;              ///< rad (sign ignored)
};

/// The envelope sample of a velocity (m/s, north, east, down) and an attitude (rad).
inline EnvelopeSample MakeEnvelopeSample(double v_north, double v_east, double v_down, double pitch, double roll) {
  return {std::hypot(v_north, v_east), std::abs(v_down), std::abs(pitch), std::abs(roll)};
}

struct MonitorConfig {
  BankStructure structure = BankStructure::kDedicated;
  std::vector<ResidualSpec> residuals;  ///< empty: one per output of the bank, default weights
  DetectorParams detector;
  std::vector<ChannelThreshold> thresholds;  ///< one per residual; empty: nothing is ever declared
                                             ///< (calibration mode: statistics only)
  EnvelopeLimits envelope;
  double warmup_s = 1.0;  ///< s from the first sample during which nothing is declared
  double clear_s = 1.0;   ///< s the statistic must stay at or below the threshold to clear an alarm
  /// Events the monitor keeps between TakeEvents() / ClearEvents() calls (>= 1; raised to one more
  /// than the number of residuals, the most one sample can make). When the ring is full the oldest
  /// is overwritten and counted in StepCounters::events_dropped. Reserved at construction.
  int event_capacity = 256;
};

enum class AlarmLevel : uint8_t { kNone = 0, kWarning = 1, kAlarm = 2 };

/// What Step() did with a sample. A rejected sample changes nothing in the monitor (no observer,
/// residual, detector, alarm or envelope state moves, samples() does not advance); it is counted in
/// StepCounters. The checks run in this order and the first that fails names the status.
enum class StepStatus : uint8_t {
  kOk = 0,                     ///< the sample was taken
  kRejectedWrongSize,          ///< u or y has not input_names().size() / output_names().size() entries
  kRejectedNonFiniteInput,     ///< some u(i) is NaN or Inf
  kRejectedNonFiniteOutput,    ///< some y(j) is NaN or Inf
  kRejectedNonFiniteEnvelope,  ///< the envelope is enabled and an EnvelopeSample field is NaN or Inf
};
/// "ok", "rejected_wrong_size", "rejected_non_finite_input", "rejected_non_finite_output",
/// "rejected_non_finite_envelope".
const char* StepStatusName(StepStatus s);

/// The envelope limits, in the order of EnvelopeLimits' fields (and the bits of
/// MonitorEvent::envelope_violated).
enum class EnvelopeLimit : uint8_t { kHorizontalSpeed = 0, kVerticalSpeed = 1, kPitch = 2, kRoll = 3 };
inline constexpr int kNumEnvelopeLimits = 4;
/// "horizontal speed", "vertical speed", "pitch", "roll"; and their units " m/s", " m/s", " rad", " rad".
const char* EnvelopeLimitName(EnvelopeLimit l);
const char* EnvelopeLimitUnit(EnvelopeLimit l);

/// Counters of Step() since construction, for flight code to test (no exception, no message).
struct StepCounters {
  long accepted = 0;             ///< samples taken (== FdiMonitor::samples())
  long rejected_wrong_size = 0;  ///< per StepStatus
  long rejected_non_finite_input = 0;
  long rejected_non_finite_output = 0;
  long rejected_non_finite_envelope = 0;
  long events_dropped = 0;  ///< events overwritten in the full event ring before they were taken
  /// The last rejection: its status (kOk if none yet), the samples() count when it came, and the
  /// index of the first offending entry: into input_names() (input), output_names() (output), an
  /// EnvelopeLimit (envelope); -1 for a wrong size.
  StepStatus last_rejection = StepStatus::kOk;
  long last_rejection_sample = -1;
  int last_rejection_index = -1;

  long rejected() const {
    return rejected_wrong_size + rejected_non_finite_input + rejected_non_finite_output + rejected_non_finite_envelope;
  }
};

enum class MonitorEventKind : uint8_t {
  kWarning,         ///< fdi_warning: a detection outside the envelope (level 1)
  kAlarm,           ///< fdi_alarm: a detection inside the envelope (level 2)
  kConfirmation,    ///< fdi_confirmation: a warning still detecting at re-entry becomes an alarm
  kClear,           ///< fdi_clear: an alarm's statistic stayed at or below the threshold for clear_s
  kWarningCleared,  ///< fdi_warning_cleared: a warning's detection ended outside the envelope
  kEnvelopeExit,    ///< envelope_exit
  kEnvelopeEntry,   ///< envelope_entry
};
/// The kind as written in events.csv: "fdi_warning", "fdi_alarm", "fdi_confirmation", "fdi_clear",
/// "fdi_warning_cleared", "envelope_exit", "envelope_entry".
const char* EventKindName(MonitorEventKind kind);

/// A warning, alarm, confirmation or clearing, or an envelope exit or entry: numbers only (no text is
/// made in Step(); EventChannel() and EventDetail() make it when it is written).
struct MonitorEvent {
  long sample = 0;
  double t = 0.0;  ///< s, sample * sample_dt
  MonitorEventKind kind = MonitorEventKind::kAlarm;
  int residual = -1;  ///< index into residual_channels(); -1 for envelope events
  /// Residual events: s~ at the event, and the residual's threshold (NaN without thresholds).
  double statistic = std::numeric_limits<double>::quiet_NaN();
  double threshold = std::numeric_limits<double>::quiet_NaN();
  int isolated_output = -1;  ///< residual events: isolated_output() of the residual at the event
  /// Exit and warning events: bit i set where EnvelopeLimit i is exceeded; the sample's values
  /// (|.|, m/s and rad) and the limits, indexed by EnvelopeLimit.
  uint8_t envelope_violated = 0;
  double envelope_value[kNumEnvelopeLimits] = {0.0, 0.0, 0.0, 0.0};
  double envelope_limit[kNumEnvelopeLimits] = {0.0, 0.0, 0.0, 0.0};

  bool violates(EnvelopeLimit l) const { return (envelope_violated >> static_cast<int>(l)) & 1u; }
};

/// The text of an event as events.csv writes it (not for the flight path: these allocate).
/// EventChannel: the residual channel ("" for envelope events). EventDetail: e.g.
/// "s~ = 41.2 > 25 (threshold)", "every residual but gyro_x's detects", "; largest normalized error: c"
/// (global), "; outside the envelope: roll 0.2 rad > 0.1745 rad", "back inside the identification
/// envelope", "at or below the threshold for 1 s"; numbers with 4 significant digits ("%.4g").
class FdiMonitor;
std::string EventChannel(const MonitorEvent& event, const FdiMonitor& monitor);
std::string EventDetail(const MonitorEvent& event, const FdiMonitor& monitor);

/// Name suffix of a collapse residual ("gyro_x.flat"), and whether a residual channel has it.
inline constexpr const char* kCollapseSuffix = ".flat";
bool IsCollapseResidual(const std::string& channel);

/// The residual channels a monitor of this bank and configuration has, in the order of
/// FdiMonitor::residual_channels(), without building its observers (for log columns and
/// calibrators). It does not validate: the constructor does.
std::vector<std::string> ResidualChannels(const Bank& bank, const MonitorConfig& config);

/// Default weight m of output j of a model: 1 / (variance of its one-step prediction error, raw
/// units), from the model's innovation_covariance when present (S_jj scale_j^2), else from its
/// identification fit ((1 - one_step_vaf / 100) scale_j^2, floored at 1e-6 scale_j^2), else
/// 1 / scale_j^2. So a fault-free R of one output is about chi-square with one degree of freedom.
double DefaultWeight(const StateSpaceModel& model, int output);

class FdiMonitor {
 public:
  /// kDedicated: a bank of single-output models; kGlobal and kGeneralized: a bank of exactly one
  /// model on all outputs (kGeneralized needs its innovation_covariance). sample_dt: s between
  /// Step() calls. Throws MonitorConfigError / ModelError.
  FdiMonitor(const Bank& bank, const MonitorConfig& config, double sample_dt);
  ~FdiMonitor();
  FdiMonitor(FdiMonitor&&) noexcept;
  FdiMonitor& operator=(FdiMonitor&&) noexcept;

  /// Inputs Step() takes, in this order (the union of the models' inputs, first-seen order).
  const std::vector<std::string>& input_names() const;
  /// Outputs (sensor channels) Step() takes, in this order: the bank's, then those only kinematic
  /// residuals use (their prediction() is NaN).
  const std::vector<std::string>& output_names() const;
  /// Residual channels, in the order of residual(), statistic(), alarm().
  const std::vector<std::string>& residual_channels() const;

  /// One sample: u (raw, input_names order), y (raw, output_names order), where the vehicle is.
  /// Returns kOk, or why the sample was rejected (the monitor is then as if it never came; see
  /// StepStatus and counters()). Never throws, never allocates, makes no text, on any path (pass
  /// VectorXd: an Eigen expression, e.g. a matrix column, becomes a temporary in the caller).
  [[nodiscard]] StepStatus Step(const Eigen::VectorXd& u, const Eigen::VectorXd& y,
                                const EnvelopeSample& envelope) noexcept;
  /// Accepted and rejected samples and dropped events since construction.
  const StepCounters& counters() const;
  /// The configuration the monitor runs (as given to the constructor).
  const MonitorConfig& config() const;

  /// After Step(): per residual channel.
  const Eigen::VectorXd& residual() const;              ///< R_k (after smoothing)
  const Eigen::VectorXd& statistic() const;             ///< s_k
  const Eigen::VectorXd& persistent_statistic() const;  ///< s~_k (NaN during warm-up)
  const std::vector<AlarmLevel>& alarm() const;
  /// Per residual channel: index into output_names() of the output it names as faulty, -1 if none
  /// (dedicated: the output the channel is named after; generalized: output j; global: the output with
  /// the largest normalized error e_j^2 / S_jj at the residual's last update, frozen from a
  /// warning or alarm until it clears).
  const std::vector<int>& isolated_output() const;
  /// One-step predictions y^[k | k-1] of every output (raw, output_names order) by the observer that
  /// produces that output's residual (held between a slow model's steps).
  const Eigen::VectorXd& prediction() const;
  bool inside_envelope() const;
  long samples() const;
  /// The events since the last TakeEvents() / ClearEvents(), oldest first: event(0) ..
  /// event(event_count() - 1) (no allocation: for flight code), then ClearEvents().
  std::size_t event_count() const;
  const MonitorEvent& event(std::size_t i) const;
  void ClearEvents();
  /// The same events moved into a vector (allocates: for tools and tests).
  std::vector<MonitorEvent> TakeEvents();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The generalized observers of one model on all outputs: observer j uses every output but j, with
/// the Kalman gain of the model's innovation form (process noise K S K', measurement noise S, cross
/// covariance K S; S = innovation_covariance) restricted to the other outputs. Its prediction of
/// output j never saw sensor j: the virtual sensor for reconfiguration.
class GeneralizedObservers {
 public:
  /// Throws ModelError if the model has no innovation_covariance or fewer than 2 outputs.
  explicit GeneralizedObservers(const StateSpaceModel& full_model);
  ~GeneralizedObservers();
  GeneralizedObservers(GeneralizedObservers&&) noexcept;
  GeneralizedObservers& operator=(GeneralizedObservers&&) noexcept;

  const StateSpaceModel& model() const;
  /// One sample of the model's period: u raw (model.inputs order), y raw (model.outputs order).
  /// kRejectedWrongSize / kRejectedNonFiniteInput / kRejectedNonFiniteOutput leave the observers
  /// as they were (and Prediction() as the last accepted sample made it). Never throws.
  [[nodiscard]] StepStatus Step(const Eigen::VectorXd& u, const Eigen::VectorXd& y) noexcept;
  /// Prediction y^[k | k-1] of every output by observer j (raw units), formed by the last Step().
  const Eigen::VectorXd& Prediction(int j) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace helisim::fdi
