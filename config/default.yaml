# Default parameters, one section per module (the kSection of its config struct).
sampler:
  concentration: 1.0        # points; alpha, DP concentration: weight of a new cluster in the urn
  deletion_probability: 0.5  # probability; rho, each remembered point is forgotten per frame
  aux_points: 20            # points; M, auxiliary points per cluster in the transition (memory)
  particles: 4              # particles; L, particles of the sequential Monte Carlo
  sweeps: 2                 # sweeps per frame; S: the sequential pass plus S - 1 rejuvenation sweeps
  split_merge_moves: 40     # moves; split-merge proposals per rejuvenation sweep (clusters born in the frame)
  split_merge_radius: 0.25  # m; a split-merge move acts on the points this close to one point
  prior_mean: [0.0, 0.0, 0.0]   # m; mu0, prior mean of cluster centres (map frame)
  prior_mean_strength: 0.002    # points; kappa0, strength of mu0 (new-cluster predictive ~0.45 m wide)
  prior_cov_dof: 50.0           # points; nu0, NIW degrees of freedom, > d + 1 = 4
  prior_cov_scale: [0.0184, 0.0, 0.0,
                    0.0, 0.0184, 0.0,
                    0.0, 0.0, 0.0184]  # m^2; Psi0, NIW scale, row-major 3x3: prior mean Sigma = (2 cm)^2 I
  prior_colour_counts: 4.0      # counts; q0, symmetric Dirichlet prior per colour bin
  prior_angle_shape: 2.0        # dimensionless; a0, Gamma shape of the angle rate lambda
  prior_angle_rate: 1.0         # angle units; b0, Gamma rate of lambda (prior mean lambda = 2)
  ess_fraction: 0.5         # fraction of L; resample when ESS < ess_fraction * L
  threads: 2                # threads over particles; output does not depend on it (on a machine whose cores are busy, 1 can be faster: BENCHMARKS.md, segmentation time)
decision:
  search_radius: 0.8           # m, gate: landmarks whose mean is farther from the cluster mean are never candidates, unless the filter's gate reaches farther
  use_gaussian_kl: true        # switch, gate on KL(N_o || N_l)
  max_gaussian_kl: 25.0        # nats, threshold on KL(N_o || N_l)
  use_offset_covariance: true  # switch, KL against the landmark widened by the filter's uncertainty of where it lies relative to the robot
  use_gaussian_w2: true        # switch, gate on the 2-Wasserstein distance of pairs without the offset covariance (with it the filter's uncertainty judges the location)
  max_gaussian_w2: 0.5         # m, threshold on W2(N_o, N_l)
  use_exponential_kl: false    # switch, gate and score on KL(Exp_o || Exp_l); off: its limit is one-sided in the rate ratio, the H^2 gate is symmetric (docs/model.md section 6, step 2)
  max_exponential_kl: 1.5      # nats, threshold on KL(Exp_o || Exp_l)
  use_exponential_h2: true     # switch, gate on the squared Hellinger distance of the angles
  max_exponential_h2: 0.4      # dimensionless in (0, 1], threshold on H^2(Exp_o, Exp_l)
  use_categorical_kl: true     # switch, gate on KL(Cat_o || Cat_l) (ignored without colour)
  max_categorical_kl: 0.5      # nats, threshold on KL(Cat_o || Cat_l)
  weight_gaussian_kl: 1.0      # dimensionless >= 0, score weight of KL(N) / max_gaussian_kl
  weight_gaussian_w2: 1.0      # dimensionless >= 0, score weight of W2 / max_gaussian_w2
  weight_exponential_kl: 0.5   # dimensionless >= 0, score weight of KL(Exp) / max_exponential_kl
  weight_exponential_h2: 0.5   # dimensionless >= 0, score weight of H^2 / max_exponential_h2
  weight_categorical_kl: 1.0   # dimensionless >= 0, score weight of KL(Cat) / max_categorical_kl
  use_continuation: true       # switch, a cluster continuing a mixture component is a part of that component's landmark (docs/model.md section 6, step 3)
  part_angle_gates: false      # switch, parts (a second piece of a landmark another cluster took, a continued component) must pass the angle gates too; false judges them on place and colour
  piece_bounds: true           # switch, a second piece (another cluster took its landmark) and a continued component pass on place by the Gaussian KL or W2 gate, and a second piece on colour up to -ln of its share of the object in view (docs/model.md section 6, step 3); false: the gates of a part alone
  new_landmark_pieces: true    # switch, a cluster left new that touches a larger one of the frame (no empty voxel between them) and passes against it as a second piece is absorbed by the landmark that one becomes (an object the sampler cut at first sight; docs/model.md section 6, step 3)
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
  meas_view_share: 0.25       # dimensionless: share of the cluster spread added to its noise (partial views)
  gate_chi2: 11.345          # dimensionless: Mahalanobis^2 gate on an association (chi2, 3 dof, 99 %)
  max_active_landmarks: 500  # landmarks: cap on the landmarks in the filter state
  eviction_age_s: 60.0       # s: a landmark unseen this long leaves the state (re-enters when re-observed)
pipeline:
  seed: 1                    # integer: seed of the one random generator of a run
  min_landmark_points: 30    # points: smaller clusters are shown but never become landmarks
  max_landmark_std: 0.3      # m: clusters with a larger std along their longest axis (walls, floor) are never mapped
  border_margin: 8           # px: clusters with a point this near the image border (cut by the view) are never mapped; 0 = off
  min_outline_edge: 0.1      # fraction in [0, 1]: clusters whose outline steps back (farther surface or no depth) in less than this share of its samples (a piece of a wall or the floor, surrounded by the same surface) are never mapped; 0 = off
  outline_gap: 0.05          # m (> 0): how much farther than the cluster the surface outside its outline must be (plus 3 sigma of ekf/meas_depth_coeff's depth noise) to count as behind it
  map_landmark_std: 0.05     # m: position std a landmark of a loaded map (earlier session) enters the filter with
  use_odometry: true         # switch: false runs a constant-pose motion model (no odometry tf)
  no_odometry_trans: 0.05    # m: translation noise std per frame when use_odometry is false
  no_odometry_rot: 0.05      # rad: rotation noise std per frame when use_odometry is false
  start: relocalize          # name: "relocalize" finds the robot in a loaded map by its landmarks before mapping into it (an empty map starts here); "origin": the start pose is the map's origin
relocalization:
  min_matches: 3             # landmarks (>= 3): matches a transform must explain to place the robot in the map
  min_match_share: 0.5       # fraction in (0, 1]: of the recent landmarks the transform must explain
  candidates_per_landmark: 5 # landmarks (>= 1): map landmarks of the most similar signatures kept per recent landmark
  distance_tolerance: 0.3    # m: pairwise distances in the map and in view may differ by this (partial views)
  ambiguity_margin: 1        # matches (>= 1): the best transform needs this many more than any distinct one (symmetric layouts)
  distinct_distance: 0.5     # m: transforms that place some landmark this far apart are distinct
  max_position_std: 0.05     # m: a pose found must be this precise at the robot (position std) to be taken
  max_heading_std: 0.025     # rad: ... and this precise in heading (about 1.4 degrees)
  window_s: 10.0             # s: landmarks seen this recently (placed by odometry) are searched for in the map
  lost_after_frames: 5       # frames (>= 1): tracking is lost after this many in a row whose associations all failed (gated, or landmarks near and none matched), two landmarks or more among the failures
ros:
  input: cloud                                        # name: "cloud" (PointCloud2) or "images" (depth + colour + camera_info)
  cloud_topic: /camera/depth_registered/points        # topic: PointCloud2 of the Kinect (openni/freenect name)
  depth_topic: /camera/depth_registered/image_raw     # topic: registered depth, 32FC1 (m) or 16UC1 (mm); input "images"
  colour_topic: /camera/rgb/image_rect_color          # topic: rgb8/bgr8 colour image, "" for none; input "images"
  info_topic: /camera/rgb/camera_info                 # topic: CameraInfo whose K back-projects the depth; input "images"
  map_frame: map                                      # frame: the fixed frame of the map and the pose
  odom_frame: odom                                    # frame: odometry (tf odom -> base_frame)
  base_frame: base_link                               # frame: the robot base (tf base_frame -> cloud frame: camera extrinsics)
  map_path: ""                                        # file: SQLite map, loaded at start if it exists; in mapping mode saved at exit, every autosave_period and on ~save_map; never written in localization mode
  mode: mapping                                       # name: "mapping", or "localization" (landmarks correct the pose; the map is never changed nor written)
  tf_timeout: 0.1                                     # s (wall clock): how long a frame waits for its transforms before it is skipped, <= 10
  tf_rate: 20.0                                       # Hz: rate of the map -> odom broadcast (identity until the first estimate)
  tf_tolerance: 0.1                                   # s: map -> odom is stamped now + this (as amcl's transform_tolerance)
  sync_queue: 10                                      # messages: per input kept while pairing depth, colour and camera_info; input "images"
  sync_slop: 0.02                                     # s: largest stamp spread of a paired depth/colour/camera_info set; input "images"
  input_timeout: 5.0                                  # s (wall clock): no input this long is warned (naming the topic) and a diagnostics warning
  autosave_period: 60.0                               # s (wall clock): the worker saves the map to map_path this often; 0 = off
  save_after_reset: false                             # switch: after ~reset, may the exit save and autosave replace the map file of the earlier session
  diagnostics_window: 30                              # frames: /diagnostics gives each stage's median time over the latest this many
  path_max_poses: 10000                               # poses: the ~path message keeps the latest this many
features:
  min_depth: 0.3            # m, points with sensor depth z below are dropped
  max_depth: 8.0            # m, points with sensor depth z above are dropped
  leaf: 0.03                # m, voxel grid edge (thesis: ~3 cm)
  outlier_removal: false    # switch, statistical outlier removal after the voxel grid
  outlier_neighbours: 20    # points, neighbours of the mean-distance statistic (PCL's MeanK)
  outlier_stddev: 1.0       # standard deviations, mean-distance rejection threshold
  plane_removal: true       # switch, remove dominant planes (floor, walls, table) with RANSAC
  plane_count: 8            # planes, at most this many removed, largest first (floor, ceiling, walls, and the slices of far walls that depth noise leaves)
  plane_distance: 0.02      # m, RANSAC inlier distance to the plane
  plane_depth_noise: 0.0    # 1/m, depth noise sigma(z) = this z^2 (Kinect: 1.425e-3); the band widens to 3 sigma(z) beyond plane_distance; 0: off
  plane_iterations: 200     # iterations, RANSAC draws per plane at most (it stops sooner at 99 % confidence)
  plane_min_points: 500     # leaf x leaf squares; a plane whose inliers, projected onto it, cover fewer is kept and stops the removal
  plane_contact_height: 0.005  # m, plane inliers farther than this from it that touch a kept point stay (object bases); >= plane_distance: off
  normal_radius: 0.075      # m, neighbourhood of the normal PCA
  fpfh_radius: 0.10         # m, neighbourhood of SPFH and FPFH weighting (>= normal_radius; cost grows with it)
  colour_neighbours: 10     # points; k_c, neighbours per colour signature, the point itself included
  threads: 2                # threads, OpenMP threads of the search, normal, FPFH, colour stages (on a machine whose cores are busy, 1 can be faster: BENCHMARKS.md, segmentation time)
segmentation:                  # label-free over-segmentation ahead of the sampler (docs/model.md section 1b)
  enabled: true                # switch; segments as the sampler's units of assignment (false: every voxel alone)
  concavity_tolerance: 10.0    # deg, in (0, 90); neighbouring planes closer than this join even when concave
  sanity_check: true           # switch; LCCP's sanity criterion on connections along the planes' intersection
  smoothness: 0.1              # cell edges, >= 0; slack of the step test between neighbouring planes
  subdivision: 4               # cells per voxel edge, 1-8, where the depth noise allows (leaf / 4 = 7.5 mm)
  depth_noise: 1.425e-3        # 1/m, >= 0; Kinect depth noise sigma(z) = depth_noise z^2
