net: traffic_light
doc: >-
  Two traffic lights at a crossing, north-south and east-west. A turn token passes between
  them, so one light goes green -> yellow -> red before the other may leave red: never both
  green (the P-invariant ns_green + ns_yellow + ew_green + ew_yellow + ns_turn + ew_turn = 1).
places:
  ns_red: {tokens: 1}
  ns_green: {}
  ns_yellow: {}
  ew_red: {tokens: 1}
  ew_green: {}
  ew_yellow: {}
  ns_turn: {tokens: 1}
  ew_turn: {}
transitions:
  - {id: ns_go, in: [ns_red, ns_turn], out: [ns_green]}
  - {id: ns_slow, in: [ns_green], out: [ns_yellow]}
  - {id: ns_stop, in: [ns_yellow], out: [ns_red, ew_turn]}
  - {id: ew_go, in: [ew_red, ew_turn], out: [ew_green]}
  - {id: ew_slow, in: [ew_green], out: [ew_yellow]}
  - {id: ew_stop, in: [ew_yellow], out: [ew_red, ns_turn]}
