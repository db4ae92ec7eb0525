# The root tree of every run (docs/trees.md):
#   TaskComplete?  - done once every grounded goal is verified from observation;
#   GuardedPlan    - memoryless guards re-checked every tick around the plan (a memory
#                    sequence compiled from the selected action sequence into PlanSlot);
#                    PlanIntact? latches a failed plan so it is not restarted;
#   Replan         - runs when a guard or an action fails: perceive, re-ground from the
#                    verified record, compose, select, swap the new plan in.
root:
  type: Selector
  name: Root
  memory: false
  children:
    - type: TaskComplete
      name: TaskComplete?
    - type: Sequence
      name: GuardedPlan
      memory: false
      children:
        - type: Guard
          name: PlanIntact?
          condition: plan_intact
        - type: Guard
          name: HoldingConsistent?
          condition: holding_consistent
        - type: PlanSlot
          name: Plan
    - type: Replan
      name: Replan
      max_replans: 8
