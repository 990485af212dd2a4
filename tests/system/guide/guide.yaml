# The graph of the system-test guide (docs/system-tests.md): the example Talker and Listener in
# two processes. The topic and the number of readers the Talker waits for come from the
# environment ($(env NAME DEFAULT)), the rate from an argument.
args:
  rate: {default: 200.0, description: "Talker publish rate in Hz"}
processes:
  - name: talker
    components:
      - type: example::Talker
        name: talker
        parameters:
          rate_hz: $(arg rate)
          max_count: 100
          wait_for_readers: $(env GUIDE_READERS 1)
        remaps: {out: $(env GUIDE_TOPIC guide/counter)}
  - name: listener
    components:
      - type: example::Listener
        name: listener
        parameters: {expected_rate_hz: $(arg rate)}
        remaps: {in: $(env GUIDE_TOPIC guide/counter)}
