# A subtree with one input port: move the hand to a pose and check it got there.
# Its includer connects `pose` to one of its own keys with a SubTree remap.
ports:
  pose: "[x, y, z, yaw] of the grasp frame to reach (m, rad, base frame)"
root:
  type: Sequence
  name: reach
  memory: true
  children:
    - type: Skill
      name: move there
      kind: move
      xi: {pose: "{pose}"}
    - type: Guard
      name: there?
      condition: ee_at_pose
      args: {pose: "{pose}"}
