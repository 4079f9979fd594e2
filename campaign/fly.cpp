// The real run function of a campaign: one scenario loaded with the run's overrides, flown.
#include <filesystem>
#include <memory>

#include "campaign/export.h"
#include "campaign/log_campaign.h"
#include "campaign/runner.h"
#include "fdi/monitor.h"
#include "sim/errors.h"

namespace helisim::campaign {

sim::Scenario PrepareCampaignScenario(const Campaign& c, const RunPlan& plan, const RunContext& ctx) {
  sim::Scenario s = LoadRunScenario(c, plan);
  if (plan.calibration) {
    s.fdi.monitor.thresholds.clear();  // statistics only: nothing is declared
  } else if (ctx.thresholds && s.fdi.enabled && !ctx.thresholds->empty()) {
    s.fdi.monitor.thresholds = *ctx.thresholds;
  }
  return s;
}

RunRecord FlyCampaignRun(const Campaign& c, const RunPlan& plan, const RunContext& ctx) {
  if (c.log_base) return RunLogCampaignRun(c, plan, ctx);  // windows of recorded logs
  try {
    const sim::Scenario s = PrepareCampaignScenario(c, plan, ctx);
    sim::RunOptions opt;
    opt.stop = ctx.stop;
    std::unique_ptr<fdi::ThresholdCalibrator> cal;
    if (plan.calibration && ctx.calibrator && s.fdi.enabled) {
      cal = std::make_unique<fdi::ThresholdCalibrator>(fdi::ResidualChannels(s.fdi.bank, s.fdi.monitor), s.dt());
      opt.calibrator = cal.get();
    }
    std::unique_ptr<TrainingCsvWriter> training;
    if (!ctx.training_csv.empty()) {
      training = std::make_unique<TrainingCsvWriter>(ctx.training_csv, ctx.residuals);
      opt.log = training.get();
    }
    const sim::RunResult r = sim::Run(s, opt);
    if (training) {
      if (r.status == sim::RunStatus::kInterrupted)
        training->Discard();
      else
        training->Commit();
    }
    if (ctx.calibrator) *ctx.calibrator = std::move(cal);
    return RecordOf(c, plan, r);
  } catch (const std::exception& e) {
    // a run that cannot be set up (trim, controller, a sampled value the loader rejects) is an
    // outcome of the campaign, recorded with its reason
    return ErrorRecord(c, plan, e.what());
  }
}

}  // namespace helisim::campaign
