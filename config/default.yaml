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
