# Net tests of the dining philosophers (docs/petri.md): with choice: first every philosopher
# takes the left fork and the net is dead (the one deadlock of its state space).
net: ../philosophers.yaml
cases:
  - name: all five take their left fork and the run ends dead
    end: dead
    fired: [philosophers/take_left0, philosophers/take_left1, philosophers/take_left2,
            philosophers/take_left3, philosophers/take_left4]
