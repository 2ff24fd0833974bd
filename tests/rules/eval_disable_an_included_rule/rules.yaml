version: 1
include: base.yaml
rules:
  # Without this rule only what rests on the table is stable: not b2, on b1.
  stable_on_stable:
    disable: true
