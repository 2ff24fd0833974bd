facts:
  - detection(d1)
  - candidate(d1, obj5, 0.04)
  - candidate(d1, obj2, 0.01)
  - candidate(d1, obj3, 0.5)
  - on(b2, b1)
  - on(b3, b1)
