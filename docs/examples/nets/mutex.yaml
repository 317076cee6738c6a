net: mutex
doc: >-
  Two processes share one critical section through a lock (Dijkstra's mutual exclusion as a
  P/T net). Each cycles idle -> critical -> idle; the lock token keeps the two critical
  places from being marked at once: the P-invariant crit1 + crit2 + lock = 1.
choice: first
places:
  idle1: {tokens: 1}
  crit1: {}
  idle2: {tokens: 1}
  crit2: {}
  lock: {tokens: 1}
transitions:
  - {id: enter1, in: [idle1, lock], out: [crit1]}
  - {id: leave1, in: [crit1], out: [idle1, lock]}
  - {id: enter2, in: [idle2, lock], out: [crit2]}
  - {id: leave2, in: [crit2], out: [idle2, lock]}
