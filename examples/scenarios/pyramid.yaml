# A pyramid whose upper blocks each rest on two (bridges): three cubes on the table 5 mm
# apart, two on them, one on top.
version: 1
models: blocks.yaml
steps:
  - {t: 0, place: {name: b1, model: cube_red, position: [0.0, -0.055, 0.025]}}
  - {t: 2, place: {name: b2, model: cube_green, position: [0.0, 0.0, 0.025]}}
  - {t: 4, place: {name: b3, model: cube_blue, position: [0.0, 0.055, 0.025]}}
  - {t: 6, place: {name: b4, model: cube_blue, position: [0.0, -0.0275, 0.075]}}
  - {t: 8, place: {name: b5, model: cube_red, position: [0.0, 0.0275, 0.075]}}
  - {t: 10, place: {name: b6, model: cube_green, position: [0.0, 0.0, 0.125]}}
