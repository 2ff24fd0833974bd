facts:
  - on(a, t)
  - on(b, t)
  - on(c, u)
