// Stage 2 of the tick: navigation (and, with reconfiguration, the virtual sensors it flies on).
#include <limits>

#include "common/controls.h"
#include "common/format.h"
#include "dynamics/rotation.h"
#include "sim/errors.h"
#include "sim/stages.h"

namespace helisim::sim {
namespace {

int ChannelOf(const std::string& name) {
  const auto c = sensors::ParseChannel(name);
  if (!c) throw SetupError("FDI model output '" + name + "' is not a sensor channel of the simulator");
  return static_cast<int>(*c);
}

int ControlOf(const std::string& name) {
  const auto i = common::ControlIndex(name);
  if (!i) throw SetupError("FDI model input '" + name + "' is not a control of the simulator");
  return *i;
}

}  // namespace

NavigateStage::NavigateStage(const Options& o) : o_(o), filter_(o.params, o.mag_field_W, o.dt) {
  if (o.reconfiguration_model) {
    const fdi::StateSpaceModel& full = *o.reconfiguration_model;
    if (std::abs(full.dt - o.dt) > 1e-9 * o.dt)
      throw SetupError("the reconfiguration model's dt (" + common::FormatDouble(full.dt) +
                       " s) must be the control tick (" + common::FormatDouble(o.dt) + " s)");
    stand_in_ = std::make_unique<fdi::GeneralizedObservers>(full);
    for (const auto& n : full.outputs) stand_in_out_.push_back(ChannelOf(n));
    for (const auto& n : full.inputs) stand_in_in_.push_back(ControlOf(n));
    su_.resize(static_cast<Eigen::Index>(stand_in_in_.size()));
    sy_.resize(static_cast<Eigen::Index>(stand_in_out_.size()));
  }
}

void NavigateStage::Run(TickSignals& s, RunRecorder& rec) {
  // the readings the filter takes: a declared channel replaced by the observer that never used it
  sensors::Readings rd = s.readings;
  if (stand_in_) {
    for (size_t i = 0; i < stand_in_in_.size(); ++i)
      su_[static_cast<Eigen::Index>(i)] = dynamics::ControlAt(s.u_prev, stand_in_in_[i]);
    for (size_t j = 0; j < stand_in_out_.size(); ++j)
      sy_[static_cast<Eigen::Index>(j)] = s.readings.value[static_cast<size_t>(stand_in_out_[j])];
    if (stand_in_->Step(su_, sy_) == fdi::StepStatus::kOk) {  // a non-finite sample is skipped
      for (size_t j = 0; j < stand_in_out_.size(); ++j) {
        const auto c = static_cast<size_t>(stand_in_out_[j]);
        if (!s.declared[c]) continue;
        rd.value[c] = stand_in_->Prediction(static_cast<int>(j))[static_cast<Eigen::Index>(j)];
        if (!reconfigured_[c]) {
          reconfigured_[c] = 1;
          rec.Event(s.t, "reconfiguration", sensors::ChannelName(static_cast<sensors::Channel>(c)),
                    "the navigation filter takes the observer estimate that does not use this sensor");
        }
      }
    }
  }
  NavEstimate& nav = s.nav;
  if (o_.from_truth) {
    nav.p_W = s.truth.p_W;
    nav.v_W = s.v_W;
    nav.q_WB = s.q_WB;
    nav.w_B = s.truth.w_B;
  } else {
    if (s.k == 0) {
      NavEstimate init;
      init.p_W = s.truth.p_W;
      init.v_W = s.v_W;
      init.q_WB = s.q_WB;
      init.w_B = s.truth.w_B;
      filter_.Initialize(init);  // aligned at the start (alignment itself is not simulated)
    }
    NavInputs in;
    in.t = s.t;
    in.gyro_B = Eigen::Vector3d(rd.value[sensors::kGyroX], rd.value[sensors::kGyroY], rd.value[sensors::kGyroZ]);
    in.acc_B = Eigen::Vector3d(rd.value[sensors::kAccX], rd.value[sensors::kAccY], rd.value[sensors::kAccZ]);
    in.gps_new = rd.fresh[sensors::kGroupGps];
    in.gps_p_W = Eigen::Vector3d(rd.value[sensors::kGpsX], rd.value[sensors::kGpsY], rd.value[sensors::kGpsZ]);
    in.gps_v_W = Eigen::Vector3d(rd.value[sensors::kGpsVx], rd.value[sensors::kGpsVy], rd.value[sensors::kGpsVz]);
    in.mag_new = rd.fresh[sensors::kGroupMag];
    in.mag_B = Eigen::Vector3d(rd.value[sensors::kMagX], rd.value[sensors::kMagY], rd.value[sensors::kMagZ]);
    in.baro_new = rd.fresh[sensors::kGroupBaro];
    in.baro_alt = rd.value[sensors::kBaroAlt] + o_.baro_reference;
    in.sonar_new = rd.fresh[sensors::kGroupSonar];
    in.sonar_range = rd.value[sensors::kSonar];
    in.sonar_valid = rd.value[sensors::kSonar] != o_.sonar_out_of_range_value;
    try {
      nav = s.k == 0 ? filter_.estimate() : filter_.Update(in);
    } catch (const NavError&) {
      // non-finite sensor values (a fault of absurd size): the estimate is lost, the run diverges
      nav = NavEstimate{};
      nav.p_W = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
    }
  }
  s.nav_euler = dynamics::EulerZyx(nav.q_WB.normalized());
}

std::string NavigateStage::UpdateStats() const {
  if (o_.from_truth) return "";
  static const char* const names[] = {"gps_pos", "gps_vel", "mag", "baro", "sonar"};
  std::string out;
  for (int i = 0; i < static_cast<int>(NavSensor::kCount); ++i) {
    const auto sn = static_cast<NavSensor>(i);
    out += std::string(i ? ", " : "") + names[i] + " " + std::to_string(filter_.accepted(sn)) + "/" +
           std::to_string(filter_.accepted(sn) + filter_.rejected(sn));
  }
  return out;
}

}  // namespace helisim::sim
