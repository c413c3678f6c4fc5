// Fuzz target: campaign plans, through loadCampaignPlan and enumerateCases, and for plans of
// a few cases validateCases (every case's scenario loaded with its overrides). The plan is
// written to <scratch>/campaigns/plan.yaml beside links to the shipped scenarios, so the
// shipped plans' `../hover_motor_loss.yaml` resolves as it does in scenarios/.
#include <cstddef>
#include <cstdint>
#include <filesystem>

#include "app/campaign_plan.h"
#include "fuzz/fuzz_support.h"

namespace {
namespace fs = std::filesystem;

// Links <scratch>/<entry> -> scenarios/<entry> for every shipped entry but campaigns/.
void linkShippedScenarios() {
  static const bool done = [] {
    const fs::path shipped = fs::path(QUADSIM_SOURCE_DIR) / "scenarios";
    for (const auto& e : fs::directory_iterator(shipped)) {
      if (e.path().filename() == "campaigns") continue;
      fs::create_symlink(e.path(), fs::path(quadsim::fuzz::scratchDir()) / e.path().filename());
    }
    return true;
  }();
  (void)done;
}

// Loading every case's scenario costs about a millisecond each: only for small plans.
constexpr size_t kMaxValidatedCases = 4;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace quadsim;
  if (size > fuzz::maxFileInputBytes()) return 0;
  linkShippedScenarios();
  const std::string path = fuzz::writeScratchFile("campaigns/plan.yaml", data, size);
  fuzz::expectOnlyInputErrors("campaign_plan", fuzz::Location::kFileAndLine, [&] {
    const CampaignPlan plan = loadCampaignPlan(path);
    const std::vector<CampaignCase> cases = enumerateCases(plan);
    fuzz::require(!cases.empty() && cases.size() <= kMaxCampaignCases, "campaign_plan",
                  std::to_string(cases.size()) + " cases");
    for (size_t k = 0; k < cases.size(); ++k)
      fuzz::require(cases[k].index == k, "campaign_plan", "case " + std::to_string(k) + " out of order");
    if (cases.size() <= kMaxValidatedCases) validateCases(plan, cases);
  });
  return 0;
}
