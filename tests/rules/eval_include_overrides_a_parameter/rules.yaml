version: 1
include: base.yaml
params:
  tolerance: 0.001
