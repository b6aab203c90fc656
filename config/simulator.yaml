# Parameters of the seeded Kinect simulator (simulate_bag --config, simulate_sequence --config,
# the benchmarks). The seed is not here: each tool takes --seed.
simulator:
  # Scene
  layout: one_room            # name: one_room, or two_rooms side by side along x joined by a door
  room_length: 8.0            # m, x extent of each room
  room_width: 6.0             # m, y extent of each room
  room_height: 2.5            # m, floor to ceiling
  door_width: 1.0             # m, opening in the shared wall (two_rooms)
  door_height: 2.0            # m, height of that opening
  boxes: 4                    # objects per room: axis-aligned boxes on the floor
  cylinders: 3                # objects per room: vertical cylinders on the floor
  spheres: 3                  # objects per room: spheres resting on the floor
  object_size_min: 0.25       # m, smallest object extent (box edge, diameter, height)
  object_size_max: 0.7        # m, largest object extent
  object_clearance: 0.5       # m, least horizontal distance from the path to an object
  floor_colour: [150, 120, 90]     # 0-255 RGB of the floor
  wall_colour: [205, 200, 185]     # 0-255 RGB of the walls
  ceiling_colour: [235, 235, 235]  # 0-255 RGB of the ceiling
  # Path
  loop_radius: 2.0            # m, radius of the circle (one_room) or of the figure-eight's lobes (two_rooms)
  waypoints: []               # m, x0 y0 x1 y1 ... of a closed loop in the map frame; [] = the default loop
  laps: 3                     # times the loop is driven (each lap revisits the same poses)
  frames_per_lap: 200         # frames, evenly spaced along the loop
  frame_rate: 10.0            # Hz, frame i is stamped start_time + i / frame_rate
  start_phase: 0.0            # fraction of the loop in [0, 1) where the first frame is (a later session starts elsewhere)
  start_time: 0.0             # s, >= 0, stamp of the first frame
  odometry_start: map         # name: "map" (odom coincides with the map at the first frame) or "identity" (a robot switched on anew)
  # Camera: a Kinect; intrinsics are given at 640x480 and scaled to width x height
  width: 640                  # px, image width
  height: 480                 # px, image height
  fx: 525.0                   # px at 640x480, focal length along x
  fy: 525.0                   # px at 640x480, focal length along y
  cx: 319.5                   # px at 640x480, principal point x
  cy: 239.5                   # px at 640x480, principal point y
  camera_height: 0.5          # m, optical centre above the base
  camera_tilt: 0.1            # rad, downward pitch of the optical axis
  min_range: 0.5              # m, nearer depths are invalid (NaN)
  max_range: 5.0              # m, farther depths are invalid (NaN)
  depth_noise: 1.425e-3       # 1/m, sigma(z) = depth_noise * z^2 (Khoshelham and Oude Elberink 2012)
  colour_noise: 3.0           # 0-255 levels, std of the Gaussian noise on each colour channel
  camera_frame: camera_rgb_optical_frame  # name, frame_id of the clouds
  # Odometry drift: Gaussian noise on each frame's increment, accumulated (the EKF's default model)
  odom_translation_noise: 0.05   # m/m, std of the forward and lateral error per metre driven
  odom_rotation_noise: 0.05      # rad/rad, std of the heading error per radian turned
  odom_rotation_per_metre: 0.02  # rad/m, std of the heading error per metre driven
