#!/usr/bin/env bash
# The install space works on its own: `cmake --install` of the catkin build staged under STAGE
# (DESTDIR: catkin's setup files have the configured install prefix baked in, and they are
# relocatable), then, in an environment that has sourced only its setup.bash (nothing of the
# build or devel space),
# the tools run, process_bag maps a simulated bag, the nodelet plugin is declared, and
# `roslaunch signature_slam slam.launch` starts the installed node, which saves its map on SIGINT.
# Usage: install_space_test.sh BUILD_DIR STAGE
set -euo pipefail
build=$1
stage=$2
rm -rf "$stage"
mkdir -p "$stage"
configured=$(sed -n 's/^CMAKE_INSTALL_PREFIX:PATH=//p' "$build/CMakeCache.txt")
DESTDIR="$stage" cmake --install "$build" >"$stage/install.log"
if grep "Installing: " "$stage/install.log" | grep -v "Installing: $stage/"; then
  echo "installed outside the stage"
  exit 1
fi
prefix="$stage$configured"
work="$stage/work"
mkdir -p "$work"

env -i HOME="$HOME" PATH=/usr/bin:/bin PREFIX="$prefix" WORK="$work" \
  ROS_HOME="$work/ros_home" ROSCONSOLE_STDOUT_LINE_BUFFERED=1 bash -euo pipefail -c '
  set +u  # the ROS setup scripts read unset variables
  source "$PREFIX/setup.bash"
  set -u
  share=$(rospack find signature_slam)
  [ "$share" = "$PREFIX/share/signature_slam" ] || { echo "rospack finds $share, not the install space"; exit 1; }
  for tool in slam_node process_bag make_bag simulate_bag map_tool evaluate_trajectory \
              ekf_replay extract_features cluster_cloud simulate_sequence; do
    [ "$tool" = slam_node ] && continue
    rosrun signature_slam "$tool" --help >/dev/null || { echo "$tool --help failed"; exit 1; }
  done
  rosrun signature_slam simulate_bag --out "$WORK/sim.bag" --config "$share/config/demo_sequence.yaml" \
    --seed 3 --frames 4 >/dev/null
  rosrun signature_slam process_bag --bag "$WORK/sim.bag" --map "$WORK/bag.db" | tail -n 1
  rosrun signature_slam map_tool info "$WORK/bag.db" | tail -n 1
  rospack plugins --attrib=plugin nodelet | grep -q "^signature_slam $PREFIX/share/signature_slam/nodelet_plugins.xml" ||
    { echo "the nodelet plugin is not declared"; rospack plugins --attrib=plugin nodelet; exit 1; }
  port=$((20000 + RANDOM % 20000))
  export ROS_MASTER_URI="http://localhost:$port"
  roslaunch -p "$port" signature_slam slam.launch map_path:="$WORK/live.db" >"$WORK/launch.log" 2>&1 &
  launch=$!
  for _ in $(seq 1 90); do grep -q "slam_node: input cloud" "$WORK/launch.log" && break; sleep 1; done
  grep -q "slam_node: input cloud" "$WORK/launch.log" || { cat "$WORK/launch.log"; exit 1; }
  kill -INT "$launch"
  wait "$launch" || true
  grep -q "no frame processed: $WORK/live.db left as it was" "$WORK/launch.log" ||
    { cat "$WORK/launch.log"; exit 1; }
  echo "install space: tools, process_bag, nodelet plugin and slam.launch work from $PREFIX"
'
