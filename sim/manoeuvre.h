#pragma once
/// \file
/// Identification manoeuvres added to the controller's output on one channel, as a pilot does in an
/// identification flight: 3211, doublet and frequency sweep. Offsets are functions of time only,
/// evaluated at the tick at which an input is set (held until the next tick).

#include <string>
#include <vector>

#include "dynamics/state.h"

namespace helisim::sim {

enum class Channel { kCol = 0, kLat = 1, kLon = 2, kPed = 3 };
enum class ManoeuvreType { k3211, kDoublet, kSweep };

bool ParseChannel(const std::string& name, Channel* channel);
std::string ChannelName(Channel channel);
std::string ManoeuvreTypeName(ManoeuvreType type);

struct Manoeuvre {
  ManoeuvreType type = ManoeuvreType::k3211;
  Channel channel = Channel::kLon;
  double start = 0.0;      ///< s, onset
  double amplitude = 0.0;  ///< rad at the rotor, added to the controller output
  double unit_time = 0.5;  ///< s, the 3211's / doublet's unit pulse length dt
  double f0 = 0.1;         ///< Hz, sweep start frequency
  double f1 = 3.0;         ///< Hz, sweep end frequency
  double duration = 30.0;  ///< s, sweep length (3211: 7 dt, doublet: 2 dt, set automatically)
  bool log_sweep = true;   ///< sweep frequency exponential (true) or linear in time

  /// Length of the manoeuvre (s).
  double Length() const;
  /// Offset (rad) at time t: 3211 = +A for 3 dt, -A for 2 dt, +A for dt, -A for dt;
  /// doublet = +A for dt, -A for dt; sweep = A sin(phi(t)) with 1 s cosine tapers at both ends.
  double Offset(double t) const;
};

/// Sum of all manoeuvre offsets per channel at time t.
dynamics::Controls ManoeuvreOffsets(const std::vector<Manoeuvre>& manoeuvres, double t);

}  // namespace helisim::sim
