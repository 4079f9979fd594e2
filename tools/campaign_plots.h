#pragma once
/// \file
/// PNG plots of a campaign's threshold validation (per method): detection probability against
/// fault magnitude, ROC curves, detection-time histograms, false-alarm rates with their intervals.

#include <string>
#include <vector>

#include "campaign/campaign.h"
#include "campaign/report.h"

namespace helisim::tools {

/// Writes detection_probability_<method>.png, roc_<method>.png, detection_times_<method>.png and
/// false_alarm_rate_<method>.png into `dir` (those that have data); returns their paths.
std::vector<std::string> WriteCampaignPlots(const campaign::Campaign& campaign, const campaign::CampaignReport& report,
                                            const std::string& dir);

}  // namespace helisim::tools
