# The example graph spread over two OS processes (`ambidex launch`, or `ambidex run --process
# talker` on one host and `--process listener` on another). The talker is restarted if it dies.
args:
  rate: {default: 10.0, description: "Talker publish rate in Hz"}
  topic: {default: counter, description: "the topic between talker and listener"}
processes:
  - name: talker
    restart: on-failure
    max_restarts: 3
    components:
      - type: example::Talker
        name: talker
        parameters: {rate_hz: $(arg rate)}
        remaps: {out: $(arg topic)}
  - name: listener
    components:
      - type: example::Listener
        name: listener
        parameters: {expected_rate_hz: $(arg rate)}
        remaps: {in: $(arg topic)}
