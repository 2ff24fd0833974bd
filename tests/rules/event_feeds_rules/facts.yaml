facts:
  - object(a)
  - object(b)
  - pose(a, 0.0)
  - pose(b, 0.5)
  - confidence(a, 50)
  - confidence(b, 50)
events:
  - seen_at(0.02)
  - seen_at(0.49)
  - seen_at(0.9)
