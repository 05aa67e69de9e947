// The explorer's entry point: the policy chosen by the configuration drives a Context.

#include "semex/explore/explorer.hpp"

#include "semex/explore/internal/paper_policy.hpp"
#include "semex/explore/internal/v2_policy.hpp"

namespace semex::explore {

ExploreResult Explore(robot::Robot& robot, const perception::PlaceClassifier& classifier, const ExplorerConfig& config,
                      const perception::GapConfig& gap_config, const perception::GapTrackerConfig& tracker_config, bool keep_images,
                      const std::function<void(const ExploreProgress&)>& progress) {
  internal::Context ctx(robot, classifier, config, gap_config, tracker_config, keep_images, progress);
  if (config.policy == Policy::kPaper) {
    internal::PaperPolicy policy(ctx);
    return policy.Run();
  }
  internal::V2Policy policy(ctx);
  return policy.Run();
}

}  // namespace semex::explore
