facts:
  - block(b1)
  - named(b1)
