facts:
  - block(a)
  - block(b)
  - block(c)
  - on(b, a)
  - on(c, b)
  - weight(b, 2)
  - weight(c, 3)
