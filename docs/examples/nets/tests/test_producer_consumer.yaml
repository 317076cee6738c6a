# Net tests of the producer/consumer example (docs/petri.md).
net: ../producer_consumer.yaml
cases:
  - name: the producer makes and delivers before the consumer takes (file order)
    steps: 4
    end: steps
    fired: [producer_consumer/make, producer_consumer/deliver, producer_consumer/make,
            producer_consumer/deliver]
