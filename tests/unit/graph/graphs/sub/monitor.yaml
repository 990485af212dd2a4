args:
  monitored: {}
processes:
  - name: receiver
    components:
      - type: test::Listener
        name: monitor
        remaps: {in: $(arg monitored)}
