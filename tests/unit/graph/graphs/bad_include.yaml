# Includes a file with an error and a file that does not exist.
include:
  - file: sub/bad.yaml
  - file: sub/missing.yaml
processes:
  - name: main
    components: []
