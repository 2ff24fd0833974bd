version: 1
include: base.yaml
rules:
  visible:
    disable: true
    when: block(?b)
    then: visible(?b)
