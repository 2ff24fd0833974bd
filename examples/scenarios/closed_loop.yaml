# The closed loop's world (examples/closed_loop.cpp): three cubes apart on the table, which
# the robot is to stack red on green on blue. The loop adds the steps its actions (and the
# scripted intervention) make.
version: 1
models: blocks.yaml
rate_hz: 10
steps:
  - {t: 0, place: {name: red, model: cube_red, position: [0.0, -0.12, 0.025]}}
  - {t: 0, place: {name: green, model: cube_green, position: [0.0, 0.0, 0.025]}}
  - {t: 0, place: {name: blue, model: cube_blue, position: [0.0, 0.12, 0.025]}}
