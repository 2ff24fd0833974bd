facts:
  - heading(b1, 1.5707963267948966)
  - heading(b2, 7.853981633974483)
  - heading(b3, 0.0)
  - candidate(d1, obj10)
  - candidate(d1, obj9)
  - candidate(d1, 'Obj1')
