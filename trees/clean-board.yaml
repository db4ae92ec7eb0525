# Goal template for clean board: pick the eraser, wipe the residual region in contact,
# lift; then the refreshed residual mask decides whether the board is clean.
root:
  type: Sequence
  name: "clean ${target}"
  memory: true
  children:
    - type: Guard
      name: scene as planned?
      condition: scene_as_planned
    - type: GoalActions
    - type: Observe
      name: observe ${target}
    - type: VerifyGoal
      name: "${target} clean?"
      goal: "${goal}"
