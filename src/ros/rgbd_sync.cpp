#include "signature_slam/ros/rgbd_sync.hpp"

#include <message_filters/sync_policies/approximate_time.h>
#include <message_filters/synchronizer.h>

#include <exception>
#include <stdexcept>
#include <string>
#include <utility>

namespace signature_slam::ros_glue {
namespace {

using sensor_msgs::CameraInfo;
using sensor_msgs::Image;
using Rgbd = message_filters::sync_policies::ApproximateTime<Image, Image, CameraInfo>;
using Depth = message_filters::sync_policies::ApproximateTime<Image, CameraInfo>;

template <class M>
ros::MessageEvent<M const> event(const boost::shared_ptr<M const>& msg) {
  // Offline (process_bag) there is no clock: the receipt time is the stamp.
  return ros::MessageEvent<M const>(msg, msg->header.stamp);
}

}  // namespace

struct RgbdSync::Impl {
  bool with_colour;
  int queue;
  double slop_s;
  Callback callback;
  std::unique_ptr<message_filters::Synchronizer<Rgbd>> rgbd;
  std::unique_ptr<message_filters::Synchronizer<Depth>> depth;
  std::exception_ptr callback_error;

  void make() {
    callback_error = nullptr;
    if (with_colour) {
      rgbd = std::make_unique<message_filters::Synchronizer<Rgbd>>(Rgbd(queue));
      rgbd->setMaxIntervalDuration(ros::Duration(slop_s));
      rgbd->registerCallback(&Impl::deliver, this);
    } else {
      depth = std::make_unique<message_filters::Synchronizer<Depth>>(Depth(queue));
      depth->setMaxIntervalDuration(ros::Duration(slop_s));
      depth->registerCallback(&Impl::deliver_depth, this);
    }
  }

  void deliver_depth(const sensor_msgs::ImageConstPtr& d,
                     const sensor_msgs::CameraInfoConstPtr& i) {
    deliver(d, nullptr, i);
  }

  // The callback runs inside the synchroniser; its exception is held until the synchroniser
  // has returned, so that the synchroniser's own state stays consistent.
  void deliver(const sensor_msgs::ImageConstPtr& d, const sensor_msgs::ImageConstPtr& c,
               const sensor_msgs::CameraInfoConstPtr& i) {
    try {
      callback(d, c, i);
    } catch (...) {
      if (!callback_error) callback_error = std::current_exception();
    }
  }

  template <class Add>
  void add(const char* what, const ros::Time& stamp, Add&& add_to_sync) {
    try {
      add_to_sync();
    } catch (const std::exception& e) {
      make();
      throw std::invalid_argument(std::string(what) + " stamped " + std::to_string(stamp.toSec()) +
                                  " s cannot be paired with the waiting messages (" + e.what() +
                                  "); pairing restarted");
    }
    if (callback_error) std::rethrow_exception(std::exchange(callback_error, nullptr));
  }
};

RgbdSync::RgbdSync(bool with_colour, int queue, double slop_s, Callback callback)
    : impl_(new Impl{with_colour, queue, slop_s, std::move(callback), nullptr, nullptr, nullptr}) {
  if (queue < 1) throw std::invalid_argument("RgbdSync: queue must be >= 1");
  if (!(slop_s >= 0.0)) throw std::invalid_argument("RgbdSync: slop must be >= 0 s");
  impl_->make();
}

RgbdSync::~RgbdSync() = default;

bool RgbdSync::with_colour() const {
  return impl_->with_colour;
}

void RgbdSync::add_depth(const sensor_msgs::ImageConstPtr& msg) {
  impl_->add("depth image", msg->header.stamp, [&] {
    if (impl_->with_colour) {
      impl_->rgbd->add<0>(event(msg));
    } else {
      impl_->depth->add<0>(event(msg));
    }
  });
}

void RgbdSync::add_colour(const sensor_msgs::ImageConstPtr& msg) {
  if (!impl_->with_colour) return;
  impl_->add("colour image", msg->header.stamp, [&] { impl_->rgbd->add<1>(event(msg)); });
}

void RgbdSync::add_info(const sensor_msgs::CameraInfoConstPtr& msg) {
  impl_->add("camera_info", msg->header.stamp, [&] {
    if (impl_->with_colour) {
      impl_->rgbd->add<2>(event(msg));
    } else {
      impl_->depth->add<1>(event(msg));
    }
  });
}

}  // namespace signature_slam::ros_glue
