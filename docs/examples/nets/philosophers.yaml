net: philosophers
doc: >-
  Dijkstra's five dining philosophers. Each takes the fork on the left, then the one on the
  right, eats, and puts both back. When all five hold their left fork nobody can go on: the
  one deadlock of the state space. The transitions that take a left fork come first in the
  file, so with choice: first a run walks straight into it.
choice: first
places:
  think0: {tokens: 1}
  think1: {tokens: 1}
  think2: {tokens: 1}
  think3: {tokens: 1}
  think4: {tokens: 1}
  left0: {}
  left1: {}
  left2: {}
  left3: {}
  left4: {}
  eat0: {}
  eat1: {}
  eat2: {}
  eat3: {}
  eat4: {}
  fork0: {tokens: 1}
  fork1: {tokens: 1}
  fork2: {tokens: 1}
  fork3: {tokens: 1}
  fork4: {tokens: 1}
transitions:
  - {id: take_left0, in: [think0, fork0], out: [left0]}
  - {id: take_left1, in: [think1, fork1], out: [left1]}
  - {id: take_left2, in: [think2, fork2], out: [left2]}
  - {id: take_left3, in: [think3, fork3], out: [left3]}
  - {id: take_left4, in: [think4, fork4], out: [left4]}
  - {id: take_right0, in: [left0, fork1], out: [eat0]}
  - {id: take_right1, in: [left1, fork2], out: [eat1]}
  - {id: take_right2, in: [left2, fork3], out: [eat2]}
  - {id: take_right3, in: [left3, fork4], out: [eat3]}
  - {id: take_right4, in: [left4, fork0], out: [eat4]}
  - {id: put_down0, in: [eat0], out: [think0, fork0, fork1]}
  - {id: put_down1, in: [eat1], out: [think1, fork1, fork2]}
  - {id: put_down2, in: [eat2], out: [think2, fork2, fork3]}
  - {id: put_down3, in: [eat3], out: [think3, fork3, fork4]}
  - {id: put_down4, in: [eat4], out: [think4, fork4, fork0]}
