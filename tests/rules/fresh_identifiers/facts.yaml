facts:
  - in_scene(a)
  - colour(a, red)
  - pose(a, 0.0)
  - remembered(b)
  - colour(b, blue)
  - pose(b, 0.9)
events:
  - seen(red, 0.01)
  - seen(blue, 0.5)
  - seen(green, 0.3)
  - seen(blue, 0.52)
