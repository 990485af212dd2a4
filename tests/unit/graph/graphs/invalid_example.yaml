# Invalid on purpose (used by graph_cli_test): three errors in one pass.
processes:
  - name: main
    components:
      - type: example::Talker
        name: talker
        parameters: {rate_hz: -5}
      - type: example::Listener
        name: listener
        remaps: {inn: counter}
      - type: example::Nope
        name: nope
