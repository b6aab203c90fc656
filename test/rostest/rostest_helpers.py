"""What the rostest scripts share: rosrun of the package's tools, waiting on a condition, and
feeding a bag to the node one cloud at a time."""
import subprocess

import rosbag
import rospy
from sensor_msgs.msg import PointCloud2
from tf2_msgs.msg import TFMessage

PKG = "signature_slam"
CLOUD_TOPIC = "/camera/depth_registered/points"


def run(*args, timeout=600):
    return subprocess.run(["rosrun", PKG] + list(args), capture_output=True, text=True,
                          timeout=timeout)


def wait_for(condition, seconds):
    deadline = rospy.Time.now() + rospy.Duration(seconds)
    while not condition() and rospy.Time.now() < deadline and not rospy.is_shutdown():
        rospy.sleep(0.1)
    return condition()


class BagFeeder:
    """Publishes a bag's clouds and transforms to the node. Each cloud goes after its transforms,
    the next only when the node has published the pose of this one: no frame is dropped, so the
    node sees exactly what process_bag reads."""

    def __init__(self, poses):
        self.poses = poses  # the list the /slam_node/pose subscriber appends to
        self.cloud_pub = rospy.Publisher(CLOUD_TOPIC, PointCloud2, queue_size=10)
        self.tf_pub = rospy.Publisher("/tf", TFMessage, queue_size=10)
        self.static_pub = rospy.Publisher("/tf_static", TFMessage, queue_size=10, latch=True)

    def feed(self, bag_path, after_cloud=lambda index: None):
        """`after_cloud(i)` runs once the node has answered the i-th cloud (from 0)."""
        clouds = 0
        with rosbag.Bag(bag_path) as bag:
            for topic, msg, _ in bag.read_messages():
                if topic == "/tf_static":
                    self.static_pub.publish(msg)
                elif topic == "/tf":
                    self.tf_pub.publish(msg)
                else:
                    count = len(self.poses)
                    rospy.sleep(0.3)
                    self.cloud_pub.publish(msg)
                    if not wait_for(lambda: len(self.poses) > count, 300):
                        raise AssertionError("no pose published for the cloud at %s"
                                             % msg.header.stamp)
                    after_cloud(clouds)
                    clouds += 1
        return clouds
