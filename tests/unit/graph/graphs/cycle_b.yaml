include:
  - file: cycle_a.yaml
processes:
  - name: b
    components: []
