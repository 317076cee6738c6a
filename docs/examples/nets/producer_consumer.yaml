net: producer_consumer
doc: >-
  A producer and a consumer joined by a buffer of capacity 3 (place capacity: a delivery
  that would overfill it is not enabled). The producer makes an item, then delivers it; the
  consumer takes one and consumes it. The buffer's bound is 3 because of the capacity, not
  because of any P-invariant: the producer and consumer run at their own pace.
choice: first
places:
  producer_ready: {tokens: 1}
  item_made: {}
  buffer: {capacity: 3}
  consumer_ready: {tokens: 1}
  item_taken: {}
transitions:
  - {id: make, in: [producer_ready], out: [item_made]}
  - {id: deliver, in: [item_made], out: [producer_ready, buffer]}
  - {id: take, in: [consumer_ready, buffer], out: [item_taken]}
  - {id: consume, in: [item_taken], out: [consumer_ready]}
