// Display colours agree with the features module's bins: a bin's representative colour falls in
// that bin, and a one-hot signature shows that colour.
#include <gtest/gtest.h>

#include "signature_slam/display/colour_display.hpp"
#include "signature_slam/features/features.hpp"

namespace signature_slam {
namespace {

TEST(ColourDisplay, RepresentativeColourFallsInItsBin) {
  for (int bin = 0; bin < kColourBins; ++bin) {
    const Eigen::Vector3f c = 255.0f * bin_colour(bin);
    EXPECT_EQ(colour_bin(static_cast<std::uint8_t>(c.x()), static_cast<std::uint8_t>(c.y()),
                         static_cast<std::uint8_t>(c.z())),
              bin);
  }
}

TEST(ColourDisplay, MixesByProbability) {
  Eigen::VectorXf probs = Eigen::VectorXf::Zero(kColourBins);
  probs(3) = 1.0f;
  EXPECT_TRUE(display_colour(probs).isApprox(bin_colour(3)));
  probs(3) = 0.5f;
  probs(7) = 0.5f;
  EXPECT_TRUE(display_colour(probs).isApprox(0.5f * (bin_colour(3) + bin_colour(7))));
  EXPECT_TRUE(display_colour(Eigen::VectorXf()).isApprox(Eigen::Vector3f::Constant(0.6f)));
  EXPECT_THROW(bin_colour(kColourBins), std::out_of_range);
}

TEST(ColourDisplay, ClusterColoursAreSaturatedAndDistinct) {
  for (std::uint64_t id = 0; id < 20; ++id) {
    const Eigen::Vector3f c = cluster_colour(id);
    EXPECT_FLOAT_EQ(c.maxCoeff(), 1.0f);                   // full value
    EXPECT_FLOAT_EQ(c.minCoeff(), 0.0f);                   // full saturation
    EXPECT_GT((c - cluster_colour(id + 1)).norm(), 0.3f);  // neighbours differ (137.5 deg apart)
  }
}

}  // namespace
}  // namespace signature_slam
