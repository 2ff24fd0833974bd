facts:
  - pose(a, 0.0, 0.0, 0.05, 1, 0, 0, 0)
  - pose(b, 0.1, 0.0, 0.025, 1, 0, 0, 0)
  - extents(a, 0.05, 0.05, 0.05)
  - extents(b, 0.05, 0.05, 0.05)
  - confidence(a, 35)
  - confidence(b, 50)
events:
  - seen(a, 0.0, 0.0, 0.05, 0.95)
  - seen(b, 0.2, 0.0, 0.025, 0.5)
