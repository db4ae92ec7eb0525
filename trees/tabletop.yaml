# Goal template for tabletop goals (in / on / at): one object to its destination. The
# compiler puts the object's guarded actions (Move above, Descend, Close, Lift, Move to the
# destination, Descend, Release, each followed by its verification guards) where
# GoalActions stands; ${where} is the container, support or place.
root:
  type: Sequence
  name: "${target} ${relation} ${where}"
  memory: true
  children:
    - type: Guard
      name: scene as planned?
      condition: scene_as_planned
    - type: GoalActions
    - type: Observe
      name: observe ${target}
    - type: VerifyGoal
      name: "${target} ${relation} ${where}?"
      goal: "${goal}"
