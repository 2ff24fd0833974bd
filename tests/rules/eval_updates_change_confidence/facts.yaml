facts:
  - block(a)
  - block(b)
  - confidence(a, 95)
  - confidence(b, 8)
events:
  - seen(a)
  - missed(b)
  - missed(b)
