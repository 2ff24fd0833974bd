# The paper's Fig. 7: small and large blue and green cubes. (a) All are registered, each with
# an id of its own. (b) The small green and the large blue cubes are removed. (c) The large
# green one is removed, and the large blue one put back. (d) All are put back: each should
# get the id it had.
version: 1
models: blocks.yaml
steps:
  - {t: 0, place: {name: small_blue, model: cube_blue, position: [0.0, -0.15, 0.025]}}
  - {t: 0, place: {name: large_blue, model: cube_blue_large, position: [0.0, -0.05, 0.035]}}
  - {t: 0, place: {name: small_green, model: cube_green, position: [0.0, 0.05, 0.025]}}
  - {t: 0, place: {name: large_green, model: cube_green_large, position: [0.0, 0.15, 0.035]}}
  - {t: 3, remove: small_green}
  - {t: 3, remove: large_blue}
  - {t: 6, remove: large_green}
  - {t: 7, place: {name: large_blue, model: cube_blue_large, position: [0.02, -0.04, 0.035], yaw_deg: 15}}
  - {t: 10, place: {name: small_green, model: cube_green, position: [-0.02, 0.06, 0.025], yaw_deg: -10}}
  - {t: 10, place: {name: large_green, model: cube_green_large, position: [0.02, 0.16, 0.035], yaw_deg: 5}}
