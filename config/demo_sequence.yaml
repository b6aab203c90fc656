# The demo bag of scripts/demo: one short lap of the simulated room at a reduced frame count.
simulator:
  laps: 1
  frames_per_lap: 30
