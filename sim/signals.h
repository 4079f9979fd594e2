#pragma once
/// \file
/// The signals of one control tick: everything the loop's stages read and write, in one struct that
/// lives for the whole run (like MuJoCo's mjData). Each stage (sim/stages.h) reads what the stages
/// before it wrote this tick, and what persists from earlier ticks (the inputs in force, the
/// channels the FDI has declared faulty); nothing else passes between stages.
///
/// Tick k (t_k = k dt), in the order of sim/loop.h:
///   sense      truth at t_k (x, its derivative and the contact under u_prev), then readings, labels
///   navigate   nav (from the readings, or the truth passed through)
///   fdi        declared, the monitor's residuals (read by the log)
///   safety     integrate (false on the last tick and once the run stops)
///   control    ref (the reference at t_k), u (held over [t_k, t_k+1))
///   wind       wind (held over [t_k, t_k+1))
///   integrate  x_next
///   log        the row of t_k

#include <array>
#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "dynamics/contact.h"
#include "dynamics/state.h"
#include "dynamics/vehicle.h"
#include "sensors/measurement.h"
#include "sensors/truth.h"
#include "sim/controller.h"

namespace helisim::fdi {
class FdiMonitor;
}

namespace helisim::sim {

struct TickSignals {
  long k = 0;      ///< tick index
  double t = 0.0;  ///< s, t_k

  // --- persists from the previous tick: what is in force over [t_{k-1}, t_k] ---
  dynamics::State x = dynamics::State::Zero();  ///< true state at t_k
  dynamics::Controls u_prev;                    ///< inputs in force at t_k (trim before t_0)
  dynamics::Wind wind_prev;                     ///< wind in force at t_k

  // --- sense: the truth at t_k and what the sensors make of it ---
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();  ///< attitude (normalized)
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();             ///< m/s, velocity over ground, NED
  Eigen::Vector3d euler = Eigen::Vector3d::Zero();           ///< rad, ZYX roll, pitch, yaw of q_WB
  dynamics::State xdot = dynamics::State::Zero();            ///< f(t_k, x, u_prev, wind_prev) with contact
  dynamics::AuxOutputs aux;                                  ///< the model's auxiliary outputs
  dynamics::ContactResult contact;                           ///< the skids' contact at t_k
  sensors::TruthSample truth;                                ///< what the sensors sample
  sensors::Readings readings;                                ///< held readings after noise and faults
  std::array<uint8_t, sensors::kNumChannels> labels{};       ///< 1 where a fault is active at t_k

  // --- navigate ---
  NavEstimate nav;                                      ///< what the controller and the envelope use at t_k
  Eigen::Vector3d nav_euler = Eigen::Vector3d::Zero();  ///< rad, ZYX roll, pitch, yaw of nav.q_WB (normalized)

  // --- fdi ---
  /// Channels the FDI has declared faulty (kept once declared; navigation's reconfiguration reads
  /// them at the next tick).
  std::array<uint8_t, sensors::kNumChannels> declared{};
  const fdi::FdiMonitor* monitor = nullptr;  ///< the monitor after this tick's step (null: no FDI)

  // --- safety ---
  bool integrate = false;  ///< advance to t_{k+1} (false on the last tick and once the run stopped)

  // --- control, wind ---
  ReferenceSample ref;   ///< the reference trajectory at t_k
  dynamics::Controls u;  ///< inputs held over [t_k, t_{k+1})
  dynamics::Wind wind;   ///< wind held over [t_k, t_{k+1})

  // --- integrate ---
  dynamics::State x_next = dynamics::State::Zero();  ///< true state at t_{k+1}
};

}  // namespace helisim::sim
