version: 1
include: base.yaml
rules:
  visible:
    when: block(?b)
    then: visible(?b)
