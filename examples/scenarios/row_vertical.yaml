# The paper's Fig. 6, vertical: six touching cubes placed one by one in a row going away
# from the camera (along the table's x). Each block after the first is seen only by its top
# face, over the one in front of it.
version: 1
models: blocks.yaml
steps:
  - {t: 0, place: {name: b1, model: cube_red, position: [-0.125, 0.0, 0.025]}}
  - {t: 2, place: {name: b2, model: cube_green, position: [-0.075, 0.0, 0.025]}}
  - {t: 4, place: {name: b3, model: cube_blue, position: [-0.025, 0.0, 0.025]}}
  - {t: 6, place: {name: b4, model: cube_red, position: [0.025, 0.0, 0.025]}}
  - {t: 8, place: {name: b5, model: cube_green, position: [0.075, 0.0, 0.025]}}
  - {t: 10, place: {name: b6, model: cube_blue, position: [0.125, 0.0, 0.025]}}
