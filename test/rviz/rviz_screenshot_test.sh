#!/usr/bin/env bash
# rviz shows the landmarks: plays a simulated bag through slam_node with rviz under Xvfb, takes a
# screenshot and checks that it holds pixels in the colours of the published landmark markers.
# A second screenshot with every display of config/slam.rviz (OUTPUT_DIR/rviz_full.png) is what
# the README shows.
# Usage: rviz_screenshot_test.sh OUTPUT_DIR   (leaves OUTPUT_DIR/rviz.png for a person to look at)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/../.." && pwd -P)
out=$1
mkdir -p "$out"
export ROSCONSOLE_STDOUT_LINE_BUFFERED=1 ROS_HOME="$out/ros_home"
port=$((20000 + RANDOM % 20000))
export ROS_MASTER_URI="http://localhost:$port"
display=$((90 + RANDOM % 100))
export DISPLAY=":$display"

pids=()
cleanup() { for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null || true; done; wait || true; }
trap cleanup EXIT

Xvfb "$DISPLAY" -screen 0 1280x800x24 -nolisten tcp >"$out/xvfb.log" 2>&1 &
pids+=($!)
rosrun signature_slam simulate_bag --out "$out/sim.bag" --config "$repo/config/demo_sequence.yaml" \
  --seed 7 --frames 12 >/dev/null
# The user's view (config/slam.rviz) with the other saturated displays (path, tf axes, cluster
# points) switched off, so that pixels in the landmarks' colours can only be landmarks.
/usr/bin/python3 "$here/check_screenshot.py" --landmarks-only "$repo/config/slam.rviz" >"$out/landmarks.rviz"
roslaunch -p "$port" signature_slam play_bag.launch bag:="$out/sim.bag" rviz:=true rate:=0.1 \
  rviz_config:="$out/landmarks.rviz" >"$out/launch.log" 2>&1 &
pids+=($!)
for _ in $(seq 1 240); do
  grep -q "player-.*process has finished" "$out/launch.log" && break
  sleep 1
done
sleep 10  # the last frames and rviz's redraw
rostopic echo -n 1 -p /slam_node/landmarks >"$out/markers.txt"
import -window root "$out/rviz.png"
/usr/bin/python3 "$here/check_screenshot.py" "$out/rviz.png" "$out/markers.txt"
