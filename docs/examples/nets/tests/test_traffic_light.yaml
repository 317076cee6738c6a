# Net tests of the traffic-light example (docs/petri.md): one full cycle of both lights.
net: ../traffic_light.yaml
cases:
  - name: north-south goes first, then east-west, then north-south again
    steps: 7
    end: steps
    fired: [traffic_light/ns_go, traffic_light/ns_slow, traffic_light/ns_stop,
            traffic_light/ew_go, traffic_light/ew_slow, traffic_light/ew_stop,
            traffic_light/ns_go]
