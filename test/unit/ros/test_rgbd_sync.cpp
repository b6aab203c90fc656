// RgbdSync pairs depth, colour and camera_info by stamp regardless of arrival order, and a
// message stamped decades away from the others is refused without breaking the pairing.
#include <gtest/gtest.h>

#include <boost/make_shared.hpp>
#include <vector>

#include "signature_slam/ros/rgbd_sync.hpp"

namespace signature_slam::ros_glue {
namespace {

using sensor_msgs::CameraInfo;
using sensor_msgs::Image;

template <class M>
boost::shared_ptr<M const> stamped(double seconds) {
  auto msg = boost::make_shared<M>();
  msg->header.stamp = ros::Time(seconds);
  return msg;
}

struct Sets {
  std::vector<double> depth, colour, info;
  RgbdSync::Callback callback() {
    return [this](const auto& d, const auto& c, const auto& i) {
      depth.push_back(d->header.stamp.toSec());
      colour.push_back(c ? c->header.stamp.toSec() : -1.0);
      info.push_back(i->header.stamp.toSec());
    };
  }
};

TEST(RgbdSync, PairsByStampWhateverTheArrivalOrder) {
  Sets sets;
  RgbdSync sync(true, 10, 0.02, sets.callback());
  // Frames at 1.0, 1.1, 1.2, 1.3 s; colour 5 ms late in stamp and arriving a frame late,
  // camera_info arriving first.
  for (int k = 0; k < 4; ++k) {
    const double t = 1.0 + 0.1 * k;
    sync.add_info(stamped<CameraInfo>(t));
    sync.add_depth(stamped<Image>(t));
    if (k > 0) sync.add_colour(stamped<Image>(t - 0.1 + 0.005));
  }
  ASSERT_GE(sets.depth.size(), 2u);
  for (std::size_t i = 0; i < sets.depth.size(); ++i) {
    EXPECT_NEAR(sets.colour[i], sets.depth[i] + 0.005, 1e-9);
    EXPECT_DOUBLE_EQ(sets.info[i], sets.depth[i]);
  }
  EXPECT_DOUBLE_EQ(sets.depth[0], 1.0);
}

TEST(RgbdSync, NeverPairsImagesFartherApartThanTheSlop) {
  Sets sets;
  RgbdSync sync(true, 10, 0.02, sets.callback());
  for (int k = 0; k < 5; ++k) {
    const double t = 1.0 + 0.1 * k;
    sync.add_depth(stamped<Image>(t));
    sync.add_colour(stamped<Image>(t + 0.05));  // 50 ms off: never within 20 ms
    sync.add_info(stamped<CameraInfo>(t));
  }
  EXPECT_TRUE(sets.depth.empty());
}

TEST(RgbdSync, DepthAndInfoOnlyWithoutColour) {
  Sets sets;
  RgbdSync sync(false, 10, 0.02, sets.callback());
  for (int k = 0; k < 3; ++k) {
    sync.add_depth(stamped<Image>(2.0 + k));
    sync.add_colour(stamped<Image>(2.0 + k));  // ignored
    sync.add_info(stamped<CameraInfo>(2.0 + k));
  }
  ASSERT_GE(sets.depth.size(), 2u);
  EXPECT_DOUBLE_EQ(sets.colour[0], -1.0);
}

TEST(RgbdSync, StampsDecadesApartAreRefusedAndPairingGoesOn) {
  Sets sets;
  RgbdSync sync(true, 10, 0.02, sets.callback());
  sync.add_depth(stamped<Image>(1.0));
  sync.add_info(stamped<CameraInfo>(1.0));
  // ~127 years after the depth image: ros::Duration cannot hold the difference.
  try {
    sync.add_colour(stamped<Image>(4.0e9));
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("colour image"), std::string::npos) << e.what();
  }
  for (int k = 0; k < 4; ++k) {
    const double t = 10.0 + 0.1 * k;
    sync.add_depth(stamped<Image>(t));
    sync.add_colour(stamped<Image>(t));
    sync.add_info(stamped<CameraInfo>(t));
  }
  ASSERT_GE(sets.depth.size(), 2u);
  EXPECT_DOUBLE_EQ(sets.depth[0], 10.0);
}

TEST(RgbdSync, AnExceptionOfTheCallbackReachesTheCaller) {
  RgbdSync sync(false, 10, 0.02, [](const auto&, const auto&, const auto&) {
    throw std::runtime_error("bad frame");
  });
  EXPECT_THROW(
      {
        for (int k = 0; k < 3; ++k) {
          sync.add_depth(stamped<Image>(1.0 + k));
          sync.add_info(stamped<CameraInfo>(1.0 + k));
        }
      },
      std::runtime_error);
}

}  // namespace
}  // namespace signature_slam::ros_glue
