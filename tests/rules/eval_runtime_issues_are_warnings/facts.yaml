facts:
  - size(a, 0)
  - size(b, 0.0)
  - size(c, -4)
  - size(d, 16)
  - count(a, 1)
events:
  - seen(a)
