net: kanban
doc: >-
  Ciardo's Kanban manufacturing system (Ciardo and Tilgner 1996; Ciardo, Marmorstein and
  Siminiceanu 2001): four cells, each with N kanban cards (here N = 4); a part in a cell is
  machined, then either done or sent back for rework, and cells 2 and 3 work in parallel
  between the synchronisations tsynch1_23 and tsynch4_23. With N = 4 the reachability graph
  has 454,475 states and 3,979,850 edges. A run picks among the enabled transitions at
  random (choice: random); the state space explores every choice.
choice: random
places:
  Pkan1: {tokens: 4}
  Pm1: {}
  Pback1: {}
  Pout1: {}
  Pkan2: {tokens: 4}
  Pm2: {}
  Pback2: {}
  Pout2: {}
  Pkan3: {tokens: 4}
  Pm3: {}
  Pback3: {}
  Pout3: {}
  Pkan4: {tokens: 4}
  Pm4: {}
  Pback4: {}
  Pout4: {}
transitions:
  - {id: tin1, in: [Pkan1], out: [Pm1]}
  - {id: tredo1, in: [Pm1], out: [Pback1]}
  - {id: tok1, in: [Pm1], out: [Pout1]}
  - {id: tback1, in: [Pback1], out: [Pm1]}
  - {id: tsynch1_23, in: [Pout1, Pkan2, Pkan3], out: [Pkan1, Pm2, Pm3]}
  - {id: tredo2, in: [Pm2], out: [Pback2]}
  - {id: tok2, in: [Pm2], out: [Pout2]}
  - {id: tback2, in: [Pback2], out: [Pm2]}
  - {id: tredo3, in: [Pm3], out: [Pback3]}
  - {id: tok3, in: [Pm3], out: [Pout3]}
  - {id: tback3, in: [Pback3], out: [Pm3]}
  - {id: tsynch4_23, in: [Pout2, Pout3, Pkan4], out: [Pkan2, Pkan3, Pm4]}
  - {id: tredo4, in: [Pm4], out: [Pback4]}
  - {id: tok4, in: [Pm4], out: [Pout4]}
  - {id: tback4, in: [Pback4], out: [Pm4]}
  - {id: tout4, in: [Pout4], out: [Pkan4]}
