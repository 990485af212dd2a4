include:
  - file: cycle_b.yaml
processes:
  - name: a
    components: []
