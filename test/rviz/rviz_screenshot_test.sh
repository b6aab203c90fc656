#!/usr/bin/env bash
# rviz shows what a user looks at: plays a simulated bag through slam_node and, under Xvfb, four
# rviz windows of config/slam.rviz: the full view, and the view without the clusters, without the
# landmarks and without the path. Each of the three is visible in the user's view when removing it
# changes enough pixels of the full view, in that layer's colours (check_screenshot.py).
# Usage: rviz_screenshot_test.sh OUTPUT_DIR   (leaves OUTPUT_DIR/full.png, the README's view)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/../.." && pwd -P)
out=$1
mkdir -p "$out"
export ROSCONSOLE_STDOUT_LINE_BUFFERED=1 ROS_HOME="$out/ros_home"
port=$((20000 + RANDOM % 20000))
export ROS_MASTER_URI="http://localhost:$port"
first_display=$((90 + RANDOM % 100))
views=(full no_clusters no_landmarks no_path)

pids=()
cleanup() { for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null || true; done; wait || true; }
trap cleanup EXIT

rosrun signature_slam simulate_bag --out "$out/sim.bag" --config "$repo/config/demo_sequence.yaml" \
  --seed 7 --frames 12 >/dev/null
# The node on simulated time, then the four rviz windows, then (once they draw) the bag.
roslaunch -p "$port" signature_slam slam.launch use_sim_time:=true >"$out/launch.log" 2>&1 &
pids+=($!)
for _ in $(seq 1 60); do rostopic list >/dev/null 2>&1 && break; sleep 1; done
for i in "${!views[@]}"; do
  view=${views[$i]}
  /usr/bin/python3 "$here/check_screenshot.py" --view "$view" "$repo/config/slam.rviz" >"$out/$view.rviz"
  Xvfb ":$((first_display + i))" -screen 0 1280x800x24 -nolisten tcp >"$out/xvfb_$view.log" 2>&1 &
  pids+=($!)
done
sleep 2
for i in "${!views[@]}"; do
  DISPLAY=":$((first_display + i))" rosrun rviz rviz -d "$out/${views[$i]}.rviz" >"$out/rviz_${views[$i]}.log" 2>&1 &
  pids+=($!)
done
for view in "${views[@]}"; do
  for _ in $(seq 1 120); do grep -q "OpenGl version" "$out/rviz_$view.log" && break; sleep 1; done
done
sleep 10  # the windows' first frames
rosbag play --clock --rate 0.1 "$out/sim.bag" >"$out/play.log" 2>&1
sleep 15  # the last frames and rviz's redraw
rostopic echo -n 1 -p /slam_node/landmarks >"$out/markers.txt"
# A window still drawing shows one flat colour: take the screenshots again until none is flat.
for _ in $(seq 1 10); do
  for i in "${!views[@]}"; do
    DISPLAY=":$((first_display + i))" import -window root "$out/${views[$i]}.png"
  done
  /usr/bin/python3 "$here/check_screenshot.py" --drawn "$out" && break
  sleep 10
done
/usr/bin/python3 "$here/check_screenshot.py" --check "$out"
