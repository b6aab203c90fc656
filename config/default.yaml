# Default parameters, one section per module (the kSection of its config struct).
sampler:
  alpha: 1.0           # points; DP concentration, weight of a new cluster in the urn
  rho: 0.5             # probability; each remembered point forgotten per frame (deletion)
  M: 20                # points; auxiliary points per cluster in the transition (memory)
  L: 4                 # particles
  S: 2                 # sweeps per frame: sequential pass plus S - 1 rejuvenation sweeps
  mu0: [0.0, 0.0, 0.0] # m; prior mean of cluster centres (map frame)
  kappa0: 0.002        # points; strength of mu0 (new-cluster predictive ~0.45 m wide)
  nu0: 50.0            # points; NIW degrees of freedom, > d + 1 = 4
  Psi0: [0.0184, 0.0, 0.0,
         0.0, 0.0184, 0.0,
         0.0, 0.0, 0.0184]  # m^2; NIW scale, row-major 3x3: prior mean Sigma = (2 cm)^2 I
  q0: 0.5              # counts; symmetric Dirichlet prior per colour bin
  a0: 2.0              # Gamma shape of the angle rate lambda
  b0: 1.0              # angle units; Gamma rate of lambda (prior mean lambda = 2)
  ess_fraction: 0.5    # fraction of L; resample when ESS < ess_fraction * L
  threads: 2           # threads over particles; output does not depend on it
decision:
  search_radius: 0.25          # m, gate: landmarks whose mean is farther from the cluster mean are never candidates
  use_gaussian_kl: true        # switch, gate on KL(N_o || N_l)
  max_gaussian_kl: 2.0         # nats, threshold on KL(N_o || N_l)
  use_gaussian_w2: true        # switch, gate on the 2-Wasserstein distance
  max_gaussian_w2: 0.1         # m, threshold on W2(N_o, N_l)
  use_exponential_kl: true     # switch, gate on KL(Exp_o || Exp_l)
  max_exponential_kl: 0.5      # nats, threshold on KL(Exp_o || Exp_l)
  use_exponential_h2: true     # switch, gate on the squared Hellinger distance of the angles
  max_exponential_h2: 0.15     # dimensionless in (0, 1], threshold on H^2(Exp_o, Exp_l)
  use_categorical_kl: true     # switch, gate on KL(Cat_o || Cat_l) (ignored without colour)
  max_categorical_kl: 0.5      # nats, threshold on KL(Cat_o || Cat_l)
  weight_gaussian_kl: 1.0      # dimensionless >= 0, score weight of KL(N) / max_gaussian_kl
  weight_gaussian_w2: 1.0      # dimensionless >= 0, score weight of W2 / max_gaussian_w2
  weight_exponential_kl: 0.5   # dimensionless >= 0, score weight of KL(Exp) / max_exponential_kl
  weight_exponential_h2: 0.5   # dimensionless >= 0, score weight of H^2 / max_exponential_h2
  weight_categorical_kl: 1.0   # dimensionless >= 0, score weight of KL(Cat) / max_categorical_kl
  merge_decay: 0.9             # dimensionless in (0, 1], factor on a landmark's weight at each merge
  covariance_floor: 1.0e-8     # m^2, floor on covariance eigenvalues in the Gaussian divergences
ekf:
  pose_model: planar         # name: "planar" (x, y, yaw; wheeled base, Turtlebot) or "6dof" (hand-held camera, tf)
  odom_trans_floor: 0.002    # m: translation noise std of any odometry increment (> 0)
  odom_trans_per_m: 0.05     # m/m: translation noise std per metre travelled
  odom_trans_per_rad: 0.01   # m/rad: translation noise std per radian turned
  odom_rot_floor: 0.002      # rad: rotation noise std of any odometry increment (> 0)
  odom_rot_per_rad: 0.05     # rad/rad: rotation noise std per radian turned
  odom_rot_per_m: 0.02       # rad/m: rotation noise std per metre travelled
  meas_floor: 0.01           # m: sensor noise std of a landmark position at depth 0 (> 0)
  meas_depth_coeff: 1.425e-3  # 1/m: sensor std growth with depth^2 (Kinect: 1.425e-3 z^2 m)
  gate_chi2: 11.345          # dimensionless: Mahalanobis^2 gate on an association (chi2, 3 dof, 99 %)
  max_active_landmarks: 500  # landmarks: cap on the landmarks in the filter state
  eviction_age_s: 60.0       # s: a landmark unseen this long leaves the state (re-enters when re-observed)
# Default parameters of signature_slam, one top-level section per module (its kSection).

# Seeded Kinect simulator (simulate_sequence, simulate_bag, benchmarks). The seed is not here:
# each tool takes --seed.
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
  frame_rate: 10.0            # Hz, frame i is stamped i / frame_rate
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
  # Odometry drift: Gaussian noise on each frame's increment, accumulated
  odom_translation_noise: 0.02   # m/m, std of the forward and lateral error per metre driven
  odom_rotation_noise: 0.02      # rad/rad, std of the heading error per radian turned
  odom_rotation_per_metre: 0.01  # rad/m, std of the heading error per metre driven
