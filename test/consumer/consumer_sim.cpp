// Links the simulator beside the core library, as a user testing a pipeline on simulated data
// would: one simulated frame through the feature stage gives observations in view.
#include <cstdio>
#include <signature_slam/common/types.hpp>
#include <signature_slam/features/features.hpp>
#include <signature_slam/sim/simulator.hpp>

int main() {
  signature_slam::SimulatorConfig cfg;
  cfg.width = 160;
  cfg.height = 120;
  signature_slam::Rng rng(3);
  signature_slam::Simulator simulator(cfg, rng);
  signature_slam::SimulatedFrame frame;
  if (!simulator.next(frame) || frame.cloud.size() != 160u * 120u) {
    std::fprintf(stderr, "consumer_sim: no 160x120 frame simulated\n");
    return 1;
  }
  const signature_slam::FeatureExtractor features{signature_slam::FeaturesConfig{}};
  const auto result = features.extract(frame.cloud, simulator.T_base_camera());
  if (result.obs.size() == 0) {
    std::fprintf(stderr, "consumer_sim: the simulated frame gave no observations\n");
    return 1;
  }
  std::printf("consumer_sim: OK (%zu observations)\n", result.obs.size());
  return 0;
}
