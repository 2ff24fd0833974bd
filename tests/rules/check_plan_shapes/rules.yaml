version: 1
# Tests written as one thinks of them; `check --plan` shows the band each gives a scan, and
# why a test gives none.
predicates:
  box: {args: [id: symbol, x: number, y: number, z: number, size: number], key: 1}
  lamp: {args: [id: symbol, x: number, y: number, reach: number], key: 1}
params:
  near: 0.07
rules:
  near: near(?a, ?b) if box(?a, ?xa, ?ya, _, _), box(?b, ?xb, ?yb, _, _), ?a != ?b, (?xa - ?xb) * (?xa - ?xb) + (?ya - ?yb) * (?ya - ?yb) < $near * $near
  "on": on(?a, ?b) if box(?a, ?xa, ?ya, ?za, _), box(?b, ?xb, ?yb, ?zb, ?sb), abs(?za - (?zb + ?sb)) < 0.01, max(abs(?xa - ?xb), abs(?ya - ?yb)) < 0.025
  lit: lit(?b) if lamp(?l, ?xl, ?yl, ?r), box(?b, ?xb, ?yb, _, _), ?xb > ?xl - ?r, ?xb < ?xl + ?r, cos(?yb - ?yl) > 0.9
