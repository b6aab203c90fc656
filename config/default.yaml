features:
  min_depth: 0.3            # m, points with sensor depth z below are dropped
  max_depth: 8.0            # m, points with sensor depth z above are dropped
  leaf: 0.03                # m, voxel grid edge (thesis: ~3 cm)
  outlier_removal: false    # switch, statistical outlier removal after the voxel grid
  outlier_mean_k: 20        # points, neighbours of the mean-distance statistic
  outlier_stddev: 1.0       # standard deviations, mean-distance rejection threshold
  plane_removal: false      # switch, remove dominant planes (floor, walls, table) with RANSAC
  plane_count: 1            # planes, at most this many removed, largest first
  plane_distance: 0.02      # m, RANSAC inlier distance to the plane
  plane_iterations: 200     # iterations, RANSAC per plane
  plane_min_points: 500     # points, a smaller plane is kept and stops the removal
  normal_radius: 0.075      # m, neighbourhood of the normal PCA
  fpfh_radius: 0.10         # m, neighbourhood of SPFH and FPFH weighting (>= normal_radius;
                            #    0.10 keeps a 640x480 frame under 25 ms, 0.15 = 5 leaves costs 1.5x)
  colour_k: 10              # points, neighbours per colour signature, the point itself included
  threads: 2                # threads, OpenMP threads of the search, normal, FPFH, colour stages
