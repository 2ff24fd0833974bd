version: 1
predicates:
  block: [symbol]
rules:
  open_if_not_closed:
    when:
      - block(?b)
      - not closed(?b)
    then: open(?b)
  closed_if_not_open:
    when:
      - block(?b)
      - not open(?b)
    then: closed(?b)
