# The paper's block set (its Section IV): small (5 cm) and large (7 cm) cubes and medium
# cylinders, in red, green and blue. A scenario names these models; LINE-MOD&HS is trained
# on them from the views below, which cover the head's default view of the table (about 40
# degrees of elevation, 0.8-1.1 m away).
version: 1
models:
  - {name: cube_red, type: cube, color: red, size: small, box: [0.05, 0.05, 0.05], rgb: [200, 30, 30]}
  - {name: cube_green, type: cube, color: green, size: small, box: [0.05, 0.05, 0.05], rgb: [30, 170, 40]}
  - {name: cube_blue, type: cube, color: blue, size: small, box: [0.05, 0.05, 0.05], rgb: [30, 60, 200]}
  - {name: cube_green_large, type: cube, color: green, size: large, box: [0.07, 0.07, 0.07], rgb: [30, 170, 40]}
  - {name: cube_blue_large, type: cube, color: blue, size: large, box: [0.07, 0.07, 0.07], rgb: [30, 60, 200]}
  - {name: cylinder_red, type: cylinder, color: red, size: medium, cylinder: {radius: 0.03, height: 0.06}, rgb: [200, 30, 30]}
  - {name: cylinder_green, type: cylinder, color: green, size: medium, cylinder: {radius: 0.03, height: 0.06}, rgb: [30, 170, 40]}
  - {name: cylinder_blue, type: cylinder, color: blue, size: medium, cylinder: {radius: 0.03, height: 0.06}, rgb: [30, 60, 200]}
views:
  azimuths: 12
  elevations_deg: [30, 45, 60]
  distances_m: [0.8, 1.05]
