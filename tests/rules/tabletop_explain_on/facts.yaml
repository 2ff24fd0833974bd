events:
  - {event: camera_moved, args: [0.0, -0.6, 0.5, 0.4242, -0.9056, 0.0, 0.0, 58.0, 45.0], t: 0.0}
  - {event: recognition, args: [linemod_hs, cube, red, small, 0.0, 0.0, 0.025, 1, 0, 0, 0, 0.05, 0.05, 0.05, 0.97], t: 0.1}
  - {event: tick, args: [], t: 0.2}
  - {event: recognition, args: [linemod_hs, cube, blue, small, 0.005, 0.0, 0.075, 1, 0, 0, 0, 0.05, 0.05, 0.05, 0.98], t: 1.0}
  - {event: recognition, args: [linemod_hs, cube, blue, small, 0.004, 0.0, 0.076, 1, 0, 0, 0, 0.05, 0.05, 0.05, 0.98], t: 1.5}
  - {event: tick, args: [], t: 2.0}
  - {event: tick, args: [], t: 3.0}
