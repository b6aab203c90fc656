#!/usr/bin/env bash
# slam.launch applies an argument only when it is given: the values of a user's parameter file
# stay (ros/map_path, ros/cloud_topic, pipeline/use_odometry, pipeline/start), a given argument wins, and
# kinect.launch sets the openni2/freenect topic names. Reads `roslaunch --dump-params`.
# Usage: launch_args_test.sh REPO WORK_DIR
set -euo pipefail
repo=$1
work=$2
mkdir -p "$work"
user="$work/user.yaml"
sed -e 's|^  map_path: ""|  map_path: /home/user/room.db|' \
  -e 's|^  cloud_topic: /camera/depth_registered/points|  cloud_topic: /my/points|' \
  -e 's|^  use_odometry: true|  use_odometry: false|' \
  -e 's|^  start: relocalize|  start: origin|' "$repo/config/default.yaml" >"$user"
expect() {  # expect PARAMS NAME VALUE
  grep -qx "$2: $3" <<<"$1" || { echo "expected $2: $3 in:"; grep -E "ros/|pipeline/|use_sim" <<<"$1"; exit 1; }
}
params=$(roslaunch --dump-params signature_slam slam.launch config:="$user")
expect "$params" /slam_node/ros/map_path /home/user/room.db
expect "$params" /slam_node/ros/cloud_topic /my/points
expect "$params" /slam_node/pipeline/use_odometry false
expect "$params" /slam_node/pipeline/start origin
if grep -q "^/use_sim_time" <<<"$params"; then echo "use_sim_time set although not given"; exit 1; fi
params=$(roslaunch --dump-params signature_slam slam.launch config:="$user" map_path:=/given.db \
  cloud_topic:=/given/points use_odometry:=true use_sim_time:=true input:=images mode:=localization start:=relocalize)
expect "$params" /slam_node/ros/map_path /given.db
expect "$params" /slam_node/ros/cloud_topic /given/points
expect "$params" /slam_node/pipeline/use_odometry true
expect "$params" /use_sim_time true
expect "$params" /slam_node/ros/input images
expect "$params" /slam_node/ros/mode localization
expect "$params" /slam_node/pipeline/start relocalize
params=$(roslaunch --dump-params signature_slam kinect.launch camera:=xtion input:=images)
expect "$params" /slam_node/ros/depth_topic /xtion/depth_registered/image_raw
expect "$params" /slam_node/ros/colour_topic /xtion/rgb/image_rect_color
expect "$params" /slam_node/ros/info_topic /xtion/rgb/camera_info
expect "$params" /slam_node/ros/cloud_topic /xtion/depth_registered/points
echo "launch arguments: applied only when given"
