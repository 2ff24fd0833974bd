version: 1
# Rules on one line: HEAD if CONDITIONS, separated by the commas outside parentheses.
predicates:
  in_scene: [symbol]
  on: [symbol, symbol]
rules:
  clear: clear(?o) if in_scene(?o), not on(_, ?o)
  above: above(?a, ?b) if on(?a, ?b)
  above_above: above(?a, ?c) if on(?a, ?b), above(?b, ?c)
  height: height(?o, ?n) if in_scene(?o), let ?n = count(above(_, ?o))
  replaced:
    replace: false
    rule: r(?o) if in_scene(?o)
