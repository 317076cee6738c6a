net: thermostat
doc: >-
  A thermostat reading a temperature in degrees Celsius (a data place with a declared range,
  which check samples instead of [0, 1]): below `low` it heats, above `high` it cools, in
  between it idles. Each firing is one control cycle back to `ready`.
params: {low: 19, high: 24}
reads:
  temp: {read: null, min: 10, max: 35, doc: the room temperature}
places:
  ready: {tokens: 1}
  heating: {}
  cooling: {}
transitions:
  - {id: heat, in: [ready], out: [heating], guard: temp < low}
  - {id: cool, in: [ready], out: [cooling], guard: temp > high}
  - {id: heat_done, in: [heating], out: [ready]}
  - {id: cool_done, in: [cooling], out: [ready]}
