facts:
  - in_scene(a)
  - in_scene(b)
  - in_scene(c)
  - on(b, a)
  - on(c, b)
