version: 1
# A sighting updates the nearest object in the scene; else it brings back a remembered one
# of its colour; else it is a new object with a fresh identifier. Only the first branch that matches fires.
predicates:
  in_scene: [symbol]
  remembered: [symbol]
  colour: {args: [symbol, symbol], key: 1}
  pose: {args: [symbol, number], key: 1}
events:
  seen: [symbol, number]
params:
  radius: 0.05
rules:
  nearby:
    when: let ?o = argmin(?c, ?d | seen(_, ?x), in_scene(?c), pose(?c, ?p), let ?d = abs(?p - ?x), ?d < $radius)
    then: nearby(?o)
updates:
  associate:
    on: seen(?colour, ?x)
    when: nearby(?o)
    do: pose(?o) = ?x
    else:
      - when:
          - remembered(?o)
          - colour(?o, ?colour)
        do:
          - forget remembered(?o)
          - create in_scene(?o)
          - pose(?o) = ?x
      - do:
          - create in_scene(new ?obj)
          - colour(?obj) = ?colour
          - pose(?obj) = ?x
