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
