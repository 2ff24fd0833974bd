facts:
  - block(b1)
  - block(b2)
  - block(b3)
  - pose(b1, 0.0, 0.0, 0.0)
  - pose(b2, 0.0, 0.0, 0.05)
  - pose(b3, 0.2, 0.0, 0.0)
