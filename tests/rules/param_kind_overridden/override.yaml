version: 1
params:
  near_distance: abc
