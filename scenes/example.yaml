# The example graph: example::Talker publishes a counter, example::Listener counts it and
# reports gaps. Same graph as scenes/example.xml (schema: docs/graphs.md).
#   ambidex graph validate scenes/example.yaml
#   ambidex run scenes/example.yaml --duration 3 --arg rate=100
args:
  rate: {default: 10.0, description: "Talker publish rate in Hz"}
  topic: {default: counter, description: "the topic between talker and listener"}
processes:
  - name: main
    components:
      - type: example::Talker
        name: talker
        parameters:
          rate_hz: $(arg rate)
        remaps:
          out: $(arg topic)
      - type: example::Listener
        name: listener
        parameters:
          expected_rate_hz: $(arg rate)
          report_period_s: 1.0
        remaps:
          in: $(arg topic)
