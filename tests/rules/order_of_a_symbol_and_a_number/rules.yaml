version: 1
predicates:
  candidate: [symbol, symbol]
rules:
  nonsense:
    when:
      - candidate(?detection, ?a)
      - ?a < 3
    then: small(?a)
