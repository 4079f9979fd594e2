#include "sim/manoeuvre.h"

#include <algorithm>
#include <cmath>

namespace helisim::sim {

bool ParseChannel(const std::string& name, Channel* channel) {
  static const char* names[] = {"col", "lat", "lon", "ped"};
  for (int i = 0; i < 4; ++i) {
    if (name == names[i]) {
      *channel = static_cast<Channel>(i);
      return true;
    }
  }
  return false;
}

std::string ChannelName(Channel channel) {
  static const char* names[] = {"col", "lat", "lon", "ped"};
  return names[static_cast<int>(channel)];
}

std::string ManoeuvreTypeName(ManoeuvreType type) {
  switch (type) {
    case ManoeuvreType::k3211:
      return "3211";
    case ManoeuvreType::kDoublet:
      return "doublet";
    case ManoeuvreType::kSweep:
      return "sweep";
  }
  return "?";
}

double Manoeuvre::Length() const {
  switch (type) {
    case ManoeuvreType::k3211:
      return 7.0 * unit_time;
    case ManoeuvreType::kDoublet:
      return 2.0 * unit_time;
    case ManoeuvreType::kSweep:
      return duration;
  }
  return 0.0;
}

double Manoeuvre::Offset(double t) const {
  // 1 ns of slack so that a boundary on a tick (t = k dt in floating point) falls on its tick
  const double tau = t - start + 1e-9;
  if (tau < 0.0 || tau >= Length()) return 0.0;
  switch (type) {
    case ManoeuvreType::k3211: {
      // pulse boundaries in units of dt: [0,3) +, [3,5) -, [5,6) +, [6,7) -
      const double k = tau / unit_time;
      if (k < 3.0) return amplitude;
      if (k < 5.0) return -amplitude;
      if (k < 6.0) return amplitude;
      return -amplitude;
    }
    case ManoeuvreType::kDoublet:
      return tau < unit_time ? amplitude : -amplitude;
    case ManoeuvreType::kSweep: {
      const double T = duration;
      double phase;
      if (log_sweep && f1 != f0) {
        const double k = std::log(f1 / f0) / T;
        phase = 2.0 * M_PI * f0 * (std::exp(k * tau) - 1.0) / k;
      } else {
        phase = 2.0 * M_PI * (f0 * tau + 0.5 * (f1 - f0) * tau * tau / T);
      }
      const double taper_len = std::min(1.0, 0.25 * T);
      double w = 1.0;
      if (tau < taper_len)
        w = 0.5 * (1.0 - std::cos(M_PI * tau / taper_len));
      else if (T - tau < taper_len)
        w = 0.5 * (1.0 - std::cos(M_PI * (T - tau) / taper_len));
      return amplitude * w * std::sin(phase);
    }
  }
  return 0.0;
}

dynamics::Controls ManoeuvreOffsets(const std::vector<Manoeuvre>& manoeuvres, double t) {
  double off[4] = {0, 0, 0, 0};
  for (const auto& m : manoeuvres) off[static_cast<int>(m.channel)] += m.Offset(t);
  dynamics::Controls c;
  c.col = off[0];
  c.lat = off[1];
  c.lon = off[2];
  c.ped = off[3];
  return c;
}

}  // namespace helisim::sim
