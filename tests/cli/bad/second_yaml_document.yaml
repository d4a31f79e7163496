# Two YAML documents in one case file: the second (after ---) would be ignored unseen.
# expect: a second YAML document
# expect: second_yaml_document.yaml:15
schema: 1
model: 3dof
flowfield:
  type: uniform
  velocity: [100, 0, 0]
fragment:
  shape: square_plate
  size: 0.02
  thickness: 0.003
release:
  position: [0, 0, 0]
---
model: 6dof
