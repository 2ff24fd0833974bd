# The paper's Fig. 6, diagonal: six cubes placed one by one corner to corner.
version: 1
models: blocks.yaml
steps:
  - {t: 0, place: {name: b1, model: cube_red, position: [-0.125, -0.125, 0.025]}}
  - {t: 2, place: {name: b2, model: cube_green, position: [-0.075, -0.075, 0.025]}}
  - {t: 4, place: {name: b3, model: cube_blue, position: [-0.025, -0.025, 0.025]}}
  - {t: 6, place: {name: b4, model: cube_red, position: [0.025, 0.025, 0.025]}}
  - {t: 8, place: {name: b5, model: cube_green, position: [0.075, 0.075, 0.025]}}
  - {t: 10, place: {name: b6, model: cube_blue, position: [0.125, 0.125, 0.025]}}
