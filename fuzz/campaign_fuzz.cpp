// libFuzzer target for the campaign reader (campaign::LoadCampaign, which also validates the
// scenario under every cell and the extremes of every distribution).
#include "campaign/campaign.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // the campaign's base scenario is named relative to the campaign file: from campaigns/
  const std::string path = helisim::fuzz::WriteInput(data, size, "campaign.yaml");
  helisim::fuzz::Expect([&] { (void)helisim::campaign::LoadCampaign(path); });
  return 0;
}
