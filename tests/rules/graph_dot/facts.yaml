facts:
  - block(b1)
  - block(b2)
  - pose(b1, 0.0, 0.0, 0.0)
  - pose(b2, 0.0, 0.0, 0.05)
