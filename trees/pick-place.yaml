# Goal template for pick-and-place: one block into its region. The compiler puts the
# block's guarded actions (Move above, Descend, Close, Lift, Move to target, Descend,
# Release, each followed by its verification guards) where GoalActions stands.
root:
  type: Sequence
  name: "${target} in ${region}"
  memory: true
  children:
    - type: Guard
      name: scene as planned?
      condition: scene_as_planned
    - type: GoalActions
    - type: Observe
      name: observe ${target}
    - type: VerifyGoal
      name: "${target} in ${region}?"
      goal: "${goal}"
