args:
  rate: {default: 5.0}
processes:
  - name: main
    components:
      - type: example::Talker
        name: talker
        parameters: {rate_hz: $(arg rate)}
