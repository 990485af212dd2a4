# A graph with arguments, an include, two processes, parameters of every type and remaps.
args:
  rate: {default: 20.0, description: "Talker rate in Hz"}
  topic: chatter
include:
  - file: sub/monitor.yaml
    args: {monitored: $(arg topic)}
processes:
  - name: sender
    restart: on-failure
    max_restarts: 2
    components:
      - type: test::Talker
        name: talker
        parameters:
          rate_hz: $(arg rate)
          label: "talker on $(arg topic)"
          gains: [1, 2.5, -3]
          names: [a, 'b']
          verbose: true
          count: 42
        remaps: {out: $(arg topic)}
  - name: receiver
    components:
      - {type: test::Listener, name: listener, parameters: {expected: 100}, remaps: {in: $(arg topic)}}
