facts:
  - mystery(a)
  - block(b1)
  - mystery(a, b)
