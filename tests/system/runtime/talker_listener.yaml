# The system-test graph: Talker and Listener in two processes, reliable QoS, a fixed number of
# messages at a fixed rate. The Talker waits until a reader is matched before its first message.
args:
  rate: {default: 1000.0, description: "Talker publish rate in Hz"}
  count: {default: 5000, description: "messages the Talker sends"}
  readers: {default: 1, description: "readers the Talker waits for before its first message"}
  security: {default: "", description: "DDS Security directory (ambidex security init); empty: none"}
security: $(arg security)
processes:
  - name: talker
    restart: on-failure
    max_restarts: 3
    components:
      - type: example::Talker
        name: talker
        parameters: {rate_hz: $(arg rate), max_count: $(arg count), wait_for_readers: $(arg readers)}
  - name: listener
    components:
      - type: example::Listener
        name: listener
        parameters: {expected_rate_hz: $(arg rate)}
