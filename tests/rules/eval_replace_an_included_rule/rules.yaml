version: 1
include: base.yaml
rules:
  visible:
    replace: true
    when:
      - block(?b)
      - pose(?b, _, _, ?z)
      - not on(_, ?b)
      - ?z < 0.01
    then: visible(?b)
