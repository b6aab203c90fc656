# Parameters of scripts/demo's run (loaded instead of default.yaml; absent keys keep the
# defaults). The simulated room's floor and walls fill most of each frame: removing the dominant
# planes leaves the objects to become landmarks, and a wider search absorbs the drift of a
# partially seen object's mean between views.
features:
  plane_removal: true   # switch: remove the dominant planes with RANSAC
  plane_count: 4        # planes: the floor and up to three walls in view
decision:
  search_radius: 0.6    # m: landmarks nearer than this are candidates
  max_gaussian_w2: 0.25 # m: threshold on W2(N_o, N_l)
  max_gaussian_kl: 5.0  # nats: threshold on KL(N_o || N_l)
