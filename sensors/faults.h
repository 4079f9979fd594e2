#pragma once
/// \file
/// Scripted sensor faults applied to the readings the flight software holds, with a ground-truth
/// label per channel and tick and an onset/end event list. Works on Readings only (no simulator),
/// so the same injector serves live runs and recorded logs.
///
/// Timing: a fault with start s and duration d is active at the ticks with
///   t >= s - 1e-9  and  t < s + d - 1e-9      (d = inf: permanent),
/// so onset and end fall exactly on ticks. Apply() must be called once per tick, in tick order,
/// also while no fault is active (the stuck and delay faults need the values before onset).
///
/// Fault types (x = the channel's value entering this fault at this tick, y = its output):
/// | type           | y while active                                                               |
/// |----------------|------------------------------------------------------------------------------|
/// | stuck          | x at the tick before onset (x at onset if the run starts in the fault); with  |
/// |                | has_value: `value` (0 = the seed paper's zero-output)                         |
/// | drift          | x + offset + rate (t_s - start), t_s the time of the latest sample (ramp)     |
/// | multiplicative | factor x (seed paper: output 50 % of nominal = 0.5)                           |
/// | noise          | x + sigma w, w ~ N(0,1) drawn per fresh sample and held between samples       |
/// | spikes         | x + (+-size with probability 1 - exp(-rate (t - t_prev sample)) per fresh     |
/// |                | sample, random sign), held until the next sample                              |
/// | intermittent   | dropouts start at Poisson rate `rate` (1/s), each lasting dropout_duration    |
/// |                | (at least one tick); during one, y = the last value before it and the group's |
/// |                | fresh flag is false (no fresh sample reaches the flight software)             |
/// | delay          | x of round(delay / dt) ticks earlier; if the fault covers every channel of a  |
/// |                | group, the group's fresh flag is delayed too                                  |
/// "Fresh sample" ticks are those with Readings::fresh of the channel's group set (the onset tick
/// counts as one). Several faults may be active at once; they apply in list order, each to the
/// output of the previous ones.
///
/// Magnitudes (value, offset, drift rate, sigma, size) are physical (channel units), or, with
/// `fraction`, fractions of the channel's reference maximum max |c - c_offset| of a fault-free
/// flight: physical = fraction x reference_max. The caller resolves reference_max (from the fault
/// entry or a model file) and passes it in; the injector only multiplies.
///
/// Randomness: fault i draws from Rng::ForComponent(master_seed, "faults.<i>.<channel>") (noise,
/// spikes) and "faults.<i>.dropout" (intermittent), only while active: a fault never changes the
/// sensor noise, so twin runs agree before its onset.

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "dynamics/param_spec.h"
#include "sensors/measurement.h"
#include "sensors/rng.h"

namespace helisim::sensors {

enum class FaultType { kStuck, kDrift, kMultiplicative, kNoise, kSpikes, kIntermittent, kDelay };

/// "stuck", "drift", "multiplicative", "noise", "spikes", "intermittent", "delay".
const char* FaultTypeName(FaultType t);
/// Every FaultTypeName, in FaultType order (the choices a loader offers).
std::vector<std::string> FaultTypeNames();
/// Inverse of FaultTypeName; false if unknown.
bool ParseFaultType(const std::string& name, FaultType* out);

/// One scripted fault (one entry of a scenario's `faults:` list).
struct FaultSpec {
  std::string target;  ///< channel ("gyro_z") or group ("gyro", "gps", "gps_pos")
  FaultType type = FaultType::kStuck;
  double start = 0.0;                                         ///< s, onset time
  double duration = std::numeric_limits<double>::infinity();  ///< s (inf: permanent)
  bool has_value = false;                                     ///< stuck: output `value` instead of the last value
  double value = 0.0;                                         ///< stuck: constant output (channel unit, or fraction)
  double offset = 0.0;                                        ///< drift: added constant (channel unit, or fraction)
  double rate = 0.0;                                          ///< drift: ramp (unit/s, or fraction/s); spikes: spikes
                                                              ///< per s; intermittent: dropouts per s
  double factor = 1.0;                                        ///< multiplicative: y = factor x
  double sigma = 0.0;                                         ///< noise: extra white noise std (unit, or fraction)
  double size = 0.0;                                          ///< spikes: outlier magnitude (unit, or fraction)
  double dropout_duration = 0.0;                              ///< intermittent: s per dropout (0: one tick)
  double delay = 0.0;                                         ///< delay: s, rounded to ticks
  bool fraction = false;                                      ///< magnitudes are fractions of reference_max
  std::vector<double> reference_max;                          ///< with fraction: one value for all target channels, or
                                                              ///< one per channel in ResolveTarget(target) order (> 0)
};

/// FieldSpec table of the numeric fields of FaultSpec (start, duration, value, offset, rate, factor,
/// sigma, size, dropout_duration, delay), for loaders: keys, units, loose ranges (-inf..inf where a
/// field's constraint depends on the type; ValidateFaultSpec checks those). `target`, `type`,
/// `has_value` (true when `value` is given), `fraction` and `reference_max` are read by hand.
const std::vector<FieldSpec<FaultSpec>>& FaultSpecNumberSpecs();

/// Empty string when `f` is valid, else one message naming the problem, e.g.
/// "unknown channel 'gyro_w' (known: ...)", "spikes rate = -1. Violated constraint: rate >= 0",
/// "start = 250 is not before the end of the run (200 s)". `run_duration` (s) may be inf.
std::string ValidateFaultSpec(const FaultSpec& f, double run_duration = std::numeric_limits<double>::infinity());
/// ValidateFaultSpec of every entry, the first problem prefixed "faults[i] (target type): ".
std::string ValidateFaultSpecs(const std::vector<FaultSpec>& faults,
                               double run_duration = std::numeric_limits<double>::infinity());

/// One line of events.csv (columns t, kind, channel, detail).
struct FaultEvent {
  double t = 0.0;       ///< s, the tick time of the onset or end
  std::string kind;     ///< "fault_onset" or "fault_end"
  std::string channel;  ///< the channel name (one event per channel of a group fault)
  std::string detail;   ///< "faults[i] drift target=gyro offset=0.5 rate=0 ..."
};

class FaultInjector {
 public:
  /// Throws FaultSpecError with ValidateFaultSpecs' message if an entry is invalid.
  FaultInjector(std::vector<FaultSpec> faults, double control_dt, uint64_t master_seed);

  /// Applies all faults active at this tick (in list order) to `r` in place. Sets labels[c] to 1
  /// where a fault is active on channel c and to 0 elsewhere (labels may be null). Appends onset
  /// and end events.
  void Apply(long tick, double t, Readings* r, std::array<uint8_t, kNumChannels>* labels);

  const std::vector<FaultEvent>& events() const { return events_; }
  const std::vector<FaultSpec>& faults() const { return faults_; }

 private:
  struct ChannelState {
    Channel channel = kGyroX;
    double scale = 1.0;  // physical = scale * magnitude (reference_max with fraction)
    Rng rng{0};
    bool has_prev = false;
    double prev_in = 0.0;         // input at the previous tick
    double stuck = 0.0;           // stuck: the held value
    double held_draw = 0.0;       // noise/spikes: the draw of the latest sample
    double held_t = 0.0;          // drift: time of the latest sample; spikes: previous sample time
    double held_out = 0.0;        // intermittent: last delivered value
    std::vector<double> history;  // delay: ring of inputs
  };
  struct Active {
    FaultSpec spec;
    std::vector<ChannelState> ch;
    bool whole_group = false;  // covers every channel of its group (one group)
    Group group = kGroupGyro;
    bool active = false;  // at the previous tick
    bool ended = false;
    int delay_ticks = 0;
    std::vector<uint8_t> fresh_history;  // delay: ring of the group's fresh flags
    int head = -1;                       // ring head (newest), shared by all channel rings
    int filled = 0;
    Rng dropout_rng{0};
    long dropout_left = 0;  // ticks left in the current dropout
  };

  std::string Detail(size_t i) const;

  std::vector<FaultSpec> faults_;
  std::vector<Active> state_;
  double dt_;
  std::vector<FaultEvent> events_;
};

}  // namespace helisim::sensors
