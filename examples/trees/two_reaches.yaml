# Ports both ways: SetBlackboard writes two poses, each SubTree instance of reach.yaml
# reads one of them as its `pose`, and the last Observe writes what it saw to `seen`.
root:
  type: Sequence
  name: two reaches
  memory: true
  children:
    - type: SetBlackboard
      value: [0.45, 0.12, 0.25, 0.0]
      output_key: "{left}"
    - type: SetBlackboard
      value: [0.45, -0.12, 0.25, 0.0]
      output_key: "{right}"
    - type: SubTree
      name: reach left
      include: reach.yaml
      remap: {pose: left}
    - type: SubTree
      name: reach right
      include: reach.yaml
      remap: {pose: right}
    - type: Observe
      objects: "{seen}"
