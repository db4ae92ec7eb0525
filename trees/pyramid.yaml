# Goal template for pyramid stacking: one brick into its slot, only on verified supports.
root:
  type: Sequence
  name: "brick at ${slot}"
  memory: true
  children:
    - type: Guard
      name: supports of ${slot} verified?
      condition: supports_verified
      args: {goal: "${goal}"}
    - type: Guard
      name: scene as planned?
      condition: scene_as_planned
    - type: GoalActions
    - type: Observe
      name: observe ${slot}
    - type: VerifyGoal
      name: "brick at ${slot}?"
      goal: "${goal}"
