facts:
  - __some(b1)
  - {pred: __aux, args: [b1]}
  - {pred: 'x y', args: [b1]}
