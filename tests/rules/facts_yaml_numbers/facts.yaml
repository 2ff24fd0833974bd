facts:
  - value(-9223372036854775808)
  - value(9223372036854775808)
  - value(1e400)
  - value(0x10)
  - {pred: value, args: [1e400]}
  - {pred: value, args: [-9223372036854775809]}
  - {pred: value, args: [12abc]}
