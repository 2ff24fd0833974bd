facts:
  - object(a)
  - in_scene(a)
  - last_seen(a, 0.0)
  - confidence(a, 15)
events:
  - {event: spawn, args: [], t: 0.1}
  - {event: tick, args: [], t: 1.0}
