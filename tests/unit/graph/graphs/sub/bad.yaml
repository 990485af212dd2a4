processes:
  - name: main
    components: []
    colour: red
