# Net tests of the mutex example (docs/petri.md). With choice: first, process 1 always wins
# the lock (the first enabled transition in file order): a run of four firings never lets
# process 2 in, which is why the state space, not one run, shows what the net can do.
net: ../mutex.yaml
cases:
  - name: with choice first, process 1 takes the lock every time
    steps: 4
    end: steps
    fired: [mutex/enter1, mutex/leave1, mutex/enter1, mutex/leave1]
  - name: no firing at all leaves the net live
    steps: 0
    end: steps
    fired: []
