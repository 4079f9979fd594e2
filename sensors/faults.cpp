#include "sensors/faults.h"

#include <algorithm>
#include <cmath>

#include "common/format.h"
#include "sensors/errors.h"

namespace helisim::sensors {
namespace {

constexpr double kTimeTol = 1e-9;   // s, onset/end tolerance on tick times
constexpr double kMaxDelay = 60.0;  // s, bound of the delay buffer

constexpr std::array<const char*, 7> kTypeNames = {"stuck",  "drift",        "multiplicative", "noise",
                                                   "spikes", "intermittent", "delay"};

// numbers in messages: 10 significant digits ("%.10g")
std::string Num(double v) { return common::FormatSignificant(v, 10); }

std::string Violated(const std::string& key, double v, const std::string& constraint) {
  return key + " = " + Num(v) + ". Violated constraint: " + constraint;
}

bool Finite(double v) { return std::isfinite(v); }

}  // namespace

const char* FaultTypeName(FaultType t) { return kTypeNames[static_cast<int>(t)]; }

std::vector<std::string> FaultTypeNames() { return {kTypeNames.begin(), kTypeNames.end()}; }

bool ParseFaultType(const std::string& name, FaultType* out) {
  for (size_t i = 0; i < kTypeNames.size(); ++i) {
    if (name == kTypeNames[i]) {
      *out = static_cast<FaultType>(i);
      return true;
    }
  }
  return false;
}

const std::vector<FieldSpec<FaultSpec>>& FaultSpecNumberSpecs() {
  using F = FaultSpec;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr const char* kSrc = "scenario";
  static const std::vector<FieldSpec<F>> specs = {
      {"start", &F::start, "s", 0.0, kInf, kSrc, "onset time (first tick with t >= start)"},
      {"duration", &F::duration, "s", 0.0, kInf, kSrc, "active time; absent = permanent (inf)"},
      {"value", &F::value, "channel unit", -kInf, kInf, kSrc, "stuck: constant output (0 = zero output)"},
      {"offset", &F::offset, "channel unit", -kInf, kInf, kSrc, "drift: added constant"},
      {"rate", &F::rate, "unit/s or 1/s", -kInf, kInf, kSrc,
       "drift: ramp rate; spikes: spikes per s; intermittent: dropouts per s"},
      {"factor", &F::factor, "-", -kInf, kInf, kSrc, "multiplicative: output factor (0.5 = 50 % of nominal)"},
      {"sigma", &F::sigma, "channel unit", 0.0, kInf, kSrc, "noise: extra white noise std"},
      {"size", &F::size, "channel unit", 0.0, kInf, kSrc, "spikes: outlier magnitude (random sign)"},
      {"dropout_duration", &F::dropout_duration, "s", 0.0, kInf, kSrc, "intermittent: length of one dropout"},
      {"delay", &F::delay, "s", 0.0, kMaxDelay, kSrc, "delay: latency added to the channel"},
  };
  return specs;
}

std::string ValidateFaultSpec(const FaultSpec& f, double run_duration) {
  const std::vector<Channel> chans = ResolveTarget(f.target);
  if (chans.empty()) {
    return "unknown channel '" + f.target + "' (known: " + KnownTargetsText() + ")";
  }
  if (!Finite(f.start) || f.start < 0.0) return Violated("start", f.start, "0 <= start < inf");
  if (std::isnan(f.duration) || !(f.duration > 0.0))
    return Violated("duration", f.duration, "duration > 0 (inf: permanent)");
  if (f.start >= run_duration) {
    return "start = " + Num(f.start) + " is not before the end of the run (" + Num(run_duration) + " s)";
  }
  switch (f.type) {
    case FaultType::kStuck:
      if (!Finite(f.value)) return Violated("stuck value", f.value, "finite");
      break;
    case FaultType::kDrift:
      if (!Finite(f.offset)) return Violated("drift offset", f.offset, "finite");
      if (!Finite(f.rate)) return Violated("drift rate", f.rate, "finite");
      break;
    case FaultType::kMultiplicative:
      if (!Finite(f.factor)) return Violated("multiplicative factor", f.factor, "finite");
      break;
    case FaultType::kNoise:
      if (!Finite(f.sigma) || f.sigma < 0.0) return Violated("noise sigma", f.sigma, "sigma >= 0");
      break;
    case FaultType::kSpikes:
      if (!Finite(f.rate) || f.rate < 0.0) return Violated("spikes rate", f.rate, "rate >= 0 (spikes per s)");
      if (!Finite(f.size) || f.size < 0.0) return Violated("spikes size", f.size, "size >= 0");
      break;
    case FaultType::kIntermittent:
      if (!Finite(f.rate) || f.rate < 0.0) {
        return Violated("intermittent rate", f.rate, "rate >= 0 (dropouts per s)");
      }
      if (!Finite(f.dropout_duration) || f.dropout_duration < 0.0) {
        return Violated("intermittent dropout_duration", f.dropout_duration, "dropout_duration >= 0");
      }
      break;
    case FaultType::kDelay:
      if (!Finite(f.delay) || f.delay < 0.0 || f.delay > kMaxDelay) {
        return Violated("delay", f.delay, "0 <= delay <= " + Num(kMaxDelay) + " s");
      }
      break;
  }
  if (f.fraction) {
    if (f.type == FaultType::kMultiplicative || f.type == FaultType::kIntermittent || f.type == FaultType::kDelay) {
      return std::string("fraction = true has no meaning for a ") + FaultTypeName(f.type) +
             " fault (only stuck value, drift, noise and spikes magnitudes scale with reference_max)";
    }
    if (f.reference_max.size() != 1 && f.reference_max.size() != chans.size()) {
      return "fraction = true needs reference_max: one value, or one per channel of '" + f.target + "' (" +
             std::to_string(chans.size()) + "), got " + std::to_string(f.reference_max.size());
    }
    for (double m : f.reference_max) {
      if (!Finite(m) || !(m > 0.0)) return Violated("reference_max", m, "0 < reference_max < inf");
    }
  }
  return {};
}

std::string ValidateFaultSpecs(const std::vector<FaultSpec>& faults, double run_duration) {
  for (size_t i = 0; i < faults.size(); ++i) {
    const std::string e = ValidateFaultSpec(faults[i], run_duration);
    if (!e.empty()) {
      return "faults[" + std::to_string(i) + "] (" + faults[i].target + " " + FaultTypeName(faults[i].type) + "): " + e;
    }
  }
  return {};
}

FaultInjector::FaultInjector(std::vector<FaultSpec> faults, double control_dt, uint64_t master_seed)
    : faults_(std::move(faults)), dt_(control_dt) {
  if (!(control_dt > 0.0) || !Finite(control_dt)) {
    throw FaultSpecError("FaultInjector: " + Violated("control_dt", control_dt, "control_dt > 0"));
  }
  const std::string e = ValidateFaultSpecs(faults_);
  if (!e.empty()) throw FaultSpecError(e);
  state_.resize(faults_.size());
  for (size_t i = 0; i < faults_.size(); ++i) {
    const FaultSpec& f = faults_[i];
    Active& a = state_[i];
    a.spec = f;
    const std::vector<Channel> chans = ResolveTarget(f.target);
    a.group = GroupOf(chans.front());
    a.whole_group = std::all_of(chans.begin(), chans.end(), [&](Channel c) { return GroupOf(c) == a.group; }) &&
                    chans.size() == ChannelsOfGroup(a.group).size();
    a.delay_ticks = f.type == FaultType::kDelay ? static_cast<int>(std::lround(f.delay / control_dt)) : 0;
    a.fresh_history.assign(a.delay_ticks + 1, 0);
    a.dropout_rng = Rng::ForComponent(master_seed, "faults." + std::to_string(i) + ".dropout");
    for (size_t k = 0; k < chans.size(); ++k) {
      ChannelState cs;
      cs.channel = chans[k];
      cs.scale = f.fraction ? f.reference_max[f.reference_max.size() == 1 ? 0 : k] : 1.0;
      cs.rng = Rng::ForComponent(master_seed, "faults." + std::to_string(i) + "." + ChannelName(chans[k]));
      cs.history.assign(a.delay_ticks + 1, 0.0);
      a.ch.push_back(std::move(cs));
    }
  }
}

std::string FaultInjector::Detail(size_t i) const {
  const FaultSpec& f = faults_[i];
  std::string d = "faults[" + std::to_string(i) + "] " + FaultTypeName(f.type) + " target=" + f.target +
                  " start=" + Num(f.start) + " duration=" + Num(f.duration);
  switch (f.type) {
    case FaultType::kStuck:
      d += f.has_value ? " value=" + Num(f.value) : " value=last";
      break;
    case FaultType::kDrift:
      d += " offset=" + Num(f.offset) + " rate=" + Num(f.rate);
      break;
    case FaultType::kMultiplicative:
      d += " factor=" + Num(f.factor);
      break;
    case FaultType::kNoise:
      d += " sigma=" + Num(f.sigma);
      break;
    case FaultType::kSpikes:
      d += " rate=" + Num(f.rate) + " size=" + Num(f.size);
      break;
    case FaultType::kIntermittent:
      d += " rate=" + Num(f.rate) + " dropout_duration=" + Num(f.dropout_duration);
      break;
    case FaultType::kDelay:
      d += " delay=" + Num(f.delay);
      break;
  }
  if (f.fraction) {
    d += " fraction of reference_max=";
    for (size_t k = 0; k < f.reference_max.size(); ++k) d += (k ? "/" : "") + Num(f.reference_max[k]);
  }
  return d;
}

void FaultInjector::Apply(long /*tick*/, double t, Readings* r, std::array<uint8_t, kNumChannels>* labels) {
  if (labels != nullptr) labels->fill(0);
  for (size_t i = 0; i < state_.size(); ++i) {
    Active& a = state_[i];
    const FaultSpec& f = a.spec;
    const bool act = t >= f.start - kTimeTol && t < f.start + f.duration - kTimeTol;
    const bool onset = act && !a.active && !a.ended;
    const bool end = !act && a.active;

    // delay rings advance every tick (values before onset are needed)
    const int ring = a.delay_ticks + 1;
    a.head = (a.head + 1) % ring;
    a.filled = std::min(a.filled + 1, ring);
    a.fresh_history[a.head] = r->fresh[a.group] ? 1 : 0;
    const int back_idx = ((a.head - std::min(a.delay_ticks, a.filled - 1)) % ring + ring) % ring;

    if (onset || end) {
      for (const ChannelState& cs : a.ch) {
        events_.push_back({t, onset ? "fault_onset" : "fault_end", ChannelName(cs.channel), Detail(i)});
      }
    }
    if (end) a.ended = true;
    a.active = act;

    // intermittent: one dropout process per fault (a lost packet loses all its channels)
    bool dropped = false;
    if (act && f.type == FaultType::kIntermittent) {
      if (a.dropout_left == 0 && a.dropout_rng.Uniform() < -std::expm1(-f.rate * dt_)) {
        a.dropout_left = std::max(1L, std::lround(f.dropout_duration / dt_));
      }
      if (a.dropout_left > 0) {
        dropped = true;
        --a.dropout_left;
      }
    }

    for (ChannelState& cs : a.ch) {
      const Channel c = cs.channel;
      const double x = r->value[c];
      cs.history[a.head] = x;
      if (act) {
        const bool sample = r->fresh[GroupOf(c)] || onset;
        double y = x;
        switch (f.type) {
          case FaultType::kStuck:
            if (onset) cs.stuck = cs.has_prev ? cs.prev_in : x;
            y = f.has_value ? cs.scale * f.value : cs.stuck;
            break;
          case FaultType::kDrift:
            if (sample) cs.held_t = t;
            y = x + cs.scale * (f.offset + f.rate * std::max(0.0, cs.held_t - f.start));
            break;
          case FaultType::kMultiplicative:
            y = f.factor * x;
            break;
          case FaultType::kNoise:
            if (sample) cs.held_draw = cs.scale * f.sigma * cs.rng.Normal();
            y = x + cs.held_draw;
            break;
          case FaultType::kSpikes:
            if (sample) {
              const double since = onset ? dt_ : t - cs.held_t;
              const bool spike = cs.rng.Uniform() < -std::expm1(-f.rate * since);
              cs.held_draw = 0.0;
              if (spike) cs.held_draw = (cs.rng.Uniform() < 0.5 ? -1.0 : 1.0) * cs.scale * f.size;
              cs.held_t = t;
            }
            y = x + cs.held_draw;
            break;
          case FaultType::kIntermittent:
            if (onset) cs.held_out = cs.has_prev ? cs.prev_in : x;
            if (dropped) {
              y = cs.held_out;
            } else {
              cs.held_out = x;
            }
            break;
          case FaultType::kDelay:
            y = cs.history[back_idx];
            break;
        }
        r->value[c] = y;
        if (labels != nullptr) (*labels)[c] = 1;
      }
      cs.prev_in = x;
      cs.has_prev = true;
    }
    if (act && dropped) {
      for (const ChannelState& cs : a.ch) r->fresh[GroupOf(cs.channel)] = false;
    }
    if (act && f.type == FaultType::kDelay && a.whole_group) r->fresh[a.group] = a.fresh_history[back_idx] != 0;
  }
}

}  // namespace helisim::sensors
