facts:
  - confidence(a, 50)
  - confidence(b, 50)
events:
  - tick
