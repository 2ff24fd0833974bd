version: 1
predicates:
  object: [symbol]
  kind: {args: [symbol, symbol], key: 1}
events:
  seen: [symbol]
updates:
  reuses_the_event:
    on: seen(?o)
    do: create object(new ?o)
  new_in_a_forget:
    on: seen(?k)
    do: forget object(new ?x)
  new_in_an_attribute:
    on: seen(?k)
    do: kind(new ?x) = ?k
  twice:
    on: seen(?k)
    do:
      - create object(new ?x)
      - create object(new ?x)
