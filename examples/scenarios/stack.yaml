# The paper's stacking experiment: six cubes stacked one by one (2 to 6 layers); after each
# layer, one `on` relation more is expected.
version: 1
models: blocks.yaml
steps:
  - {t: 0, place: {name: b1, model: cube_red, position: [0.0, 0.0, 0.025]}}
  - {t: 2, place: {name: b2, model: cube_green, position: [0.002, -0.001, 0.075], yaw_deg: 3}}
  - {t: 4, place: {name: b3, model: cube_blue, position: [-0.001, 0.002, 0.125], yaw_deg: -2}}
  - {t: 6, place: {name: b4, model: cube_red, position: [0.001, 0.0, 0.175], yaw_deg: 4}}
  - {t: 8, place: {name: b5, model: cube_green, position: [0.0, 0.002, 0.225], yaw_deg: -3}}
  - {t: 10, place: {name: b6, model: cube_blue, position: [0.002, 0.001, 0.275], yaw_deg: 1}}
