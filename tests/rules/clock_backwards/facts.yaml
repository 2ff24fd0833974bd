events:
  - {event: seen, args: [a], t: 2.0}
  - {event: seen, args: [b], t: 1.0}
