"""The shipped tree files (data, not code): the root tree of every run and the goal
templates of the task families. Installed as `bt_arbrain.trees` (docs/trees.md)."""
