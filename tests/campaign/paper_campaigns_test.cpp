// The seed paper's campaigns as shipped (scenarios/paper/): every campaign file loads with its
// scenario (the hover tables and, since issue 13, Tables 1-4 on the forward-backward and up-down
// flights, each comparing the hover bank with the envelope bank).
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "campaign/campaign.h"

namespace fs = std::filesystem;
using namespace helisim;

TEST(PaperCampaigns, EveryShippedCampaignLoads) {
  int n = 0, envelope = 0;
  for (const auto& e : fs::directory_iterator(std::string(HELISIM_SOURCE_DIR) + "/scenarios/paper")) {
    if (e.path().extension() != ".yaml") continue;
    std::ifstream in(e.path());
    std::stringstream text;
    text << in.rdbuf();
    if (text.str().find("\nscenario:") == std::string::npos) continue;  // a flight, not a campaign
    campaign::Campaign c;
    ASSERT_NO_THROW(c = campaign::LoadCampaign(e.path().string())) << e.path();
    ++n;
    if (c.methods.size() == 2 && c.methods[1].name == "envelope bank") ++envelope;
  }
  EXPECT_GE(n, 13);
  EXPECT_EQ(envelope, 8) << "Tables 1-4 on the forward-backward and up-down flights";
}
