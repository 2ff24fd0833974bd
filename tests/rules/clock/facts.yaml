events:
  - {event: seen, args: [a], t: 0.0}
  - {event: seen, args: [b], t: 1.0}
  - {event: seen, args: [a], t: 2.5}
  - {event: tick, args: [], t: 3.5}
