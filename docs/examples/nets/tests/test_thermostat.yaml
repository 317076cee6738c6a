# Net tests of the thermostat example (docs/petri.md): the guards read the temperature.
net: ../thermostat.yaml
cases:
  - name: a cold room heats
    inputs: {temp: 15}
    steps: 2
    end: steps
    fired: [thermostat/heat, thermostat/heat_done]
  - name: a hot room cools
    inputs: {temp: 30}
    steps: 2
    end: steps
    fired: [thermostat/cool, thermostat/cool_done]
  - name: a comfortable room has nothing to do
    inputs: {temp: 21}
    end: dead
    fired: []
  - name: a lower comfort band makes 21 degrees too warm
    inputs: {temp: 21}
    params: {high: 20}
    steps: 1
    end: steps
    fired: [thermostat/cool]
