"""What the rostest scripts share: rosrun of the package's tools, waiting on a condition, the
shared data folder, and feeding a bag to the node one frame at a time."""
import atexit
import json
import os
import shutil
import subprocess
import tempfile

import rosbag
import rospy
from std_srvs.srv import Trigger
from tf2_msgs.msg import TFMessage

PKG = "signature_slam"
CLOUD_TOPIC = "/camera/depth_registered/points"
DEPTH_TOPIC = "/camera/depth_registered/image_raw"
INFO_TOPIC = "/camera/rgb/camera_info"


def run(*args, timeout=600):
    return subprocess.run(["rosrun", PKG] + list(args), capture_output=True, text=True,
                          timeout=timeout)


def wait_for(condition, seconds):
    deadline = rospy.Time.now() + rospy.Duration(seconds)
    while not condition() and rospy.Time.now() < deadline and not rospy.is_shutdown():
        rospy.sleep(0.1)
    return condition()


def data_dir():
    """SIGNATURE_SLAM_DATA, else ../shared/data beside the repository (the test/ folder is a
    link into it)."""
    if os.environ.get("SIGNATURE_SLAM_DATA"):
        return os.environ["SIGNATURE_SLAM_DATA"]
    repo = os.path.dirname(os.path.dirname(os.path.dirname(os.path.realpath(__file__))))
    return os.path.join(os.path.dirname(repo), "shared", "data")


def temporary_folder(prefix):
    """A new temporary folder, removed with its contents when the test process exits (its bags
    take up to gigabytes)."""
    tmp = tempfile.mkdtemp(prefix=prefix)
    atexit.register(shutil.rmtree, tmp, True)
    return tmp


def simulated_bag(prefix, simulator_yaml, *options):
    """A bag of simulate_bag with the given 'simulator' section, in a new temporary folder;
    returns (folder, bag)."""
    tmp = temporary_folder(prefix)
    config = os.path.join(tmp, "simulator.yaml")
    with open(config, "w") as f:
        f.write(simulator_yaml)
    bag = os.path.join(tmp, "sim.bag")
    made = run("simulate_bag", "--out", bag, "--config", config, *options)
    assert made.returncode == 0, made.stderr
    return tmp, bag


def kinect_bag(prefix):
    """A bag of the real kinect_sequence frames (make_bag), in a new temporary folder; returns
    (folder, bag)."""
    tmp = temporary_folder(prefix)
    bag = os.path.join(tmp, "kinect.bag")
    made = run("make_bag", "--pcd-dir", os.path.join(data_dir(), "kinect_sequence"),
               "--prefix", "frame_", "--out", bag)
    assert made.returncode == 0, made.stderr
    return tmp, bag


def landmarks_of(path):
    """Every landmark of a map file (map_tool export)."""
    out = run("map_tool", "export", path, "--format", "json")
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)["landmarks"]


def saved_node_map(node, file_name):
    """Saves the node's map through ~save_map; returns its path (file_name under ROS_HOME)."""
    saved = rospy.ServiceProxy("/%s/save_map" % node, Trigger)()
    assert saved.success, saved.message
    return os.path.join(os.environ.get("ROS_HOME", "/tmp"), file_name)


def assert_maps_as_process_bag(test, node_map, bag, *options):
    """The node's map holds landmarks, the very ones process_bag maps from the same bag; returns
    process_bag's summary."""
    bag_map = os.path.join(os.path.dirname(bag), "process_bag.db")
    result = run("process_bag", "--bag", bag, "--map", bag_map, *options)
    test.assertEqual(result.returncode, 0, result.stderr)
    node_landmarks = landmarks_of(node_map)
    test.assertGreater(len(node_landmarks), 0)
    test.assertEqual(node_landmarks, landmarks_of(bag_map))
    return json.loads(result.stdout.splitlines()[-1])


def reset_node(node="slam_node"):
    """Waits for the node and clears the map it may have loaded from an earlier run."""
    rospy.wait_for_service("/%s/reset" % node, timeout=60)
    assert rospy.ServiceProxy("/%s/reset" % node, Trigger)().success
    rospy.sleep(1.0)


class BagFeeder:
    """Publishes a bag's frames and transforms to the node. A frame ends with a message on
    `frame_topic` (a cloud; for image bags, whose frames are a depth image, a colour image and a
    camera_info of one stamp, the camera_info that completes the set). Each frame goes after its
    transforms, the next only when the node has published the pose of this one: no frame is
    dropped, so the node sees exactly what process_bag reads."""

    def __init__(self, poses, frame_topic=CLOUD_TOPIC):
        self.poses = poses  # the list the /slam_node/pose subscriber appends to
        self.frame_topic = frame_topic
        self.publishers = {}
        self.tf_pub = rospy.Publisher("/tf", TFMessage, queue_size=10)
        self.static_pub = rospy.Publisher("/tf_static", TFMessage, queue_size=10, latch=True)

    def publisher(self, topic, msg):
        if topic not in self.publishers:
            self.publishers[topic] = rospy.Publisher(topic, type(msg), queue_size=10)
            rospy.sleep(0.5)
        return self.publishers[topic]

    @property
    def cloud_pub(self):
        return self.publishers[CLOUD_TOPIC]

    def feed(self, bag_path, after_frame=lambda index: None):
        """`after_frame(i)` runs once the node has answered the i-th frame (from 0)."""
        frames = 0
        with rosbag.Bag(bag_path) as bag:
            for topic, msg, _ in bag.read_messages():
                if topic == "/tf_static":
                    self.static_pub.publish(msg)
                elif topic == "/tf":
                    self.tf_pub.publish(msg)
                elif topic != self.frame_topic:
                    self.publisher(topic, msg).publish(msg)
                else:
                    pub = self.publisher(topic, msg)
                    count = len(self.poses)
                    rospy.sleep(0.3)
                    pub.publish(msg)
                    if not wait_for(lambda: len(self.poses) > count, 300):
                        raise AssertionError("no pose published for the frame at %s"
                                             % msg.header.stamp)
                    after_frame(frames)
                    frames += 1
        return frames
