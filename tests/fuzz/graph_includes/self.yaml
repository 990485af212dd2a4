include:
  - file: self.yaml
