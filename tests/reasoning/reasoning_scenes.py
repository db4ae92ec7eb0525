"""The reasoning tests' hand-built SceneStates: the planning benchmark's scene builders."""
from bt_arbrain.eval.bench_planning import (  # noqa: F401
    HAND,
    PYRAMID_XY,
    block,
    bowl,
    bowl_region,
    brick,
    clean_board,
    pick_place,
    pyramid,
    random_blocks,
    robot,
    stacked,
    tabletop,
)
