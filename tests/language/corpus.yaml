# The paraphrase corpus of the rules grounder (issue 14): tabletop commands as people say
# them, each with the goals a careful person means by it, and commands that must be refused
# with the reason. Our own phrasings of the kinds of task in the published instruction
# lists (Code as Policies' blocks and bowls, CLIPort/Ravens, LoHoRavens, SayCan's tabletop,
# ALFRED/VIMA-style step sequences), over the paper's scenes and tabletop scenes.
#
# Scenes are hand-built SceneStates named in bt_arbrain/eval/bench_language.py (SCENES).
# A group: `scene`, `say` (phrasings), and `expect` (goals) or `refuse` (a regular
# expression the refusal must match). Goals in short form: [in, object, container],
# [on, object, support], [at, object, place], [at_slot, slot], [clean, board, tool]; `expect:
# pyramid` is the six slots. Terms and places are the goal language's (docs/goal-language.md).
# `recorded` names the recorded LLM replies (tests/reasoning/recorded/) to the group's first
# phrasing on its scene, replayed by `arbrain bench language --planner P --replay`.
#
# Places the table offers are those no bowl covers (semantics: a block set down at a corner
# under a bowl's rim would land in the bowl): every scene's free places are listed below.

anchors:
  rgb_pick: &rgb_pick [red_block, green_block, blue_block]
  free_pick: &free_pick [top left corner, top side, top right corner, middle, right side, bottom side, bottom right corner]
  free_three: &free_three [top left corner, top side, top right corner, middle, right side, bottom side, bottom right corner]
  free_stack: &free_stack [top side, top right corner, middle, right side, bottom left corner, bottom side, bottom right corner]
  free_inbowls: &free_inbowls [top left corner, top side, top right corner, middle, bottom side]
  corners_all: &corners_all [top left corner, top right corner, bottom left corner, bottom right corner]
  corners_three: &corners_three [top left corner, top right corner, bottom right corner]
  corners_stack: &corners_stack [top right corner, bottom left corner, bottom right corner]
  rg: &rg [red_block, green_block]
  rb: &rb [red_block, blue_block]
  gb: &gb [green_block, blue_block]
  rgby: &rgby [red_block, green_block, blue_block, yellow_block]
  line_right_3: &line_right_3 [{along: right side, index: 0, count: 3}, {along: right side, index: 1, count: 3}, {along: right side, index: 2, count: 3}]
  line_top_3: &line_top_3 [{along: top side, index: 0, count: 3}, {along: top side, index: 1, count: 3}, {along: top side, index: 2, count: 3}]
  line_bottom_3: &line_bottom_3 [{along: bottom side, index: 0, count: 3}, {along: bottom side, index: 1, count: 3}, {along: bottom side, index: 2, count: 3}]
  line_top_4: &line_top_4 [{along: top side, index: 0, count: 4}, {along: top side, index: 1, count: 4}, {along: top side, index: 2, count: 4}, {along: top side, index: 3, count: 4}]
  line_right4: &line_right4 [{along: right side, index: 0, count: 4}, {along: right side, index: 1, count: 4}, {along: right side, index: 2, count: 4}, {along: right side, index: 3, count: 4}]
  line_left_4: &line_left_4 [{along: left side, index: 0, count: 4}, {along: left side, index: 1, count: 4}, {along: left side, index: 2, count: 4}, {along: left side, index: 3, count: 4}]

groups:
# ======================================================================================
# The paper's scenes: pick-and-place (three blocks and the white bowl)
# ======================================================================================
- scene: pick-place
  expect: [[in, red_block, bowl], [in, green_block, bowl], [in, blue_block, bowl]]
  say:
  - put all blocks in the bowl
  - Put every cube into the bowl.
  - tidy up the blocks into the bowl
  - put all the coloured blocks in the bowl
  - grab every block and drop it into the bowl
  - pick up each block and put it in the bowl
  - put all the blocks in the bowl
  - place every block into the bowl
  - put each block in the bowl
  - move all of the blocks into the bowl
  - put the blocks in the bowl
  - put everything in the bowl
  - put the remaining blocks into the bowl
  - fill the bowl with the blocks
  - I want all blocks in the bowl
  - I'd like every block in the bowl please
  - could you put all three blocks inside the bowl?
  - please drop all the blocks into the bowl
  - load the blocks into the bowl
  - make sure that every block is in the bowl
  - all the blocks should be in the bowl
  - the blocks go in the bowl
  - put the red, green and blue blocks in the bowl
  - bring red, green and blue blocks into the bowl
  - go ahead and put every block in the bowl
  - put the three blocks in the bowl
  - collect all the blocks in the bowl
  - transfer each of the blocks to the bowl
  - robot, put all the cubes in the bowl
  - put all of the objects into the bowl
  - can you place every single block inside the white bowl
  - put the red block, the green block and the blue block in the bowl
  - first put the red block in the bowl, then the green one, then the blue one
  - put the red block in the bowl first, then the green one, then the blue one
  - put the red block in the bowl and then the others
- scene: pick-place
  expect: [[in, red_block, bowl]]
  say:
  - put the red one in the bowl
  - put the red block in the bowl
  - put the only red block in the bowl
  - place the red cube inside the bowl
  - drop the red block into the bowl
  - please pick up the red block and put it in the bowl
  - take the red block and drop it in the bowl
  - grab the red one and place it into the bowl
  - the red block should go in the bowl
  - I would like the red block in the bowl
  - place the block closest to you in the bowl
  - put the nearest block in the bowl
  - put the block nearest to the gripper into the bowl
  - put the block that is closest to the robot in the bowl
  - put the block closest to the bottom right corner in the bowl
  - move only the red block into the bowl
  - put the second block from the right in the bowl
  - put the second block from the left in the bowl
  - could you move the red block into the white bowl?
- scene: pick-place
  expect: [[in, green_block, bowl]]
  say:
  - move the green block into the white bowl
  - put the green cube in the bowl
  - put the leftmost block in the bowl
  - put the block closest to the bowl in the bowl
  - put the block on the left in the bowl
  - drop the green one into the bowl
- scene: pick-place
  expect: [[in, blue_block, bowl]]
  say:
  - put the blue block in the bowl
  - put the block farthest from you in the bowl
  - put the rightmost block in the bowl
  - put the block furthest from the hand into the bowl
  - put the block on the right in the bowl
  - put the topmost block in the bowl
  - drop the blue cube in the bowl
- scene: pick-place
  expect: [[in, red_block, bowl], [in, blue_block, bowl]]
  recorded: {anthropic: [anthropic_pick_place_valid.json]}
  say:
  - move every block except the green one into the bowl
  - put all blocks but the green one in the bowl
  - put the blocks in the bowl except the green one
  - put the blocks in the bowl except for the green block
  - put all of the blocks into the bowl except the green block
  - put every block other than the green one in the bowl
  - put all the blocks apart from the green block into the bowl
  - put everything except the green block in the bowl
  - put the blocks that are not green in the bowl
  - put the non-green blocks in the bowl
  - put all blocks in the bowl but leave the green one where it is
  - put all the blocks in the bowl, but don't touch the green one
  - put the red and blue blocks in the bowl
  - place the red block and the blue block into the bowl
  - put the red block in the bowl and then the blue block
  - put all blocks except for the green one into the bowl
  - leave the green block alone and put the rest in the bowl
  - put the blocks in the bowl, but not the green one
- scene: pick-place
  expect: [[in, green_block, bowl]]
  say:
  - transfer all the blocks other than the red and blue ones to the bowl
  - put every block except the red one and the blue one in the bowl
- scene: pick-place
  expect: [[in, red_block, bowl], [in, green_block, bowl]]
  say:
  - put the red block in the bowl and the green one too
  - put the red block in the bowl, then the green block
  - first put the red block in the bowl, then put the green one in it
  - put the red and green blocks in the bowl
  - put the two blocks closest to you in the bowl
  - put the blocks except the blue one in the bowl
- scene: pick-place
  expect: [[in, {one_of: *rgb_pick}, bowl]]
  say:
  - put a block in the bowl
  - put any block in the bowl
  - put one of the blocks in the bowl
  - drop one block into the bowl
  - put some block in the bowl
- scene: pick-place
  expect: [[in, {one_of: *rgb_pick, distinct: p}, bowl], [in, {one_of: *rgb_pick, distinct: p}, bowl]]
  say:
  - put two blocks in the bowl
  - put any two blocks in the bowl
  - put two of the blocks into the bowl
  - drop a couple of blocks in the bowl
  - put a pair of blocks in the bowl
- scene: pick-place
  expect: [[at, red_block, top left corner]]
  say:
  - move the red block to the top left corner
  - put the red block in the top left corner
  - slide the red block over to the upper left corner
- scene: pick-place-5
  expect: [[in, red_block, bowl], [in, green_block, bowl], [in, blue_block, bowl], [in, yellow_block, bowl], [in, orange_block, bowl]]
  say:
  - put all blocks in the bowl
  - put all five blocks in the bowl
  - put everything in the bowl
  - put every cube into the bowl
- scene: pick-place-5
  expect: [[in, green_block, bowl], [in, blue_block, bowl], [in, orange_block, bowl]]
  say:
  - put all the blocks except the red and yellow ones in the bowl
  - put the green, blue and orange blocks in the bowl
  - put every block in the bowl except the red one and the yellow one
- scene: pick-place-5
  expect: [[in, yellow_block, bowl]]
  say:
  - put the block closest to the bottom right corner in the bowl
  - put the yellow block in the bowl
  - put the block nearest the lower right corner into the bowl
- scene: pick-place-dupes
  expect: [[in, red_block, bowl], [in, red_block_2, bowl]]
  say:
  - put the red blocks in the bowl
  - put both red blocks in the bowl
  - put all the red cubes into the bowl
  - put every red block in the bowl
- scene: pick-place-dupes
  expect: [[in, {one_of: [red_block, red_block_2]}, bowl]]
  say:
  - put one red block in the bowl
  - put a red block in the bowl
  - put any of the red blocks into the bowl
- scene: pick-place-dupes
  expect: [[in, blue_block, bowl]]
  say:
  - put the blue block in the bowl
  - put the block that is not red in the bowl

# ======================================================================================
# The paper's scenes: the 3-2-1 pyramid
# ======================================================================================
- scene: pyramid-flat
  expect: pyramid
  say:
  - use the six bricks to make a pyramid
  - go ahead and build a three-level pyramid
  - I'd like a pyramid made from those bricks
  - ok so I'd like a little pyramid made from those bricks
  - build a pyramid made out of the bricks
  - build a pyramid with three bricks on the bottom, two in the middle and one on top
  - build me a pyramid with those bricks, three on the bottom
- scene: pyramid-flat
  refuse: "only the 3-2-1 pyramid can be built, not 2-1"
  say:
  - build a two-level pyramid
  - build a pyramid with two bricks on the bottom and one on top
- scene: pyramid-flat
  expect: pyramid
  say:
  - build a pyramid
  - build the pyramid in the pyramid area
  - stack the bricks into a 3-2-1 pyramid
  - I want a pyramid
  - stack the bricks in the shape of a pyramid
  - make a pyramid out of the six bricks
  - assemble the bricks as a pyramid
  - put the bricks into a pyramid
  - stack the bricks
  - build a 3-2-1 pyramid
  - could you build a pyramid please
  - construct a pyramid from the bricks
  - build a pyramid with all the bricks
  - make a brick pyramid
  - build a pyramid on the pyramid area
  - form a pyramid with the six bricks
  - stack the bricks as a pyramid in the pyramid area
  - please build me a pyramid of bricks
- scene: pyramid-irregular
  recorded: {openai: [openai_pyramid_valid.json]}
  expect: pyramid
  say:
  - build a pyramid
  - build the pyramid in the pyramid area
  - stack all the bricks into a pyramid
  - make a 3-2-1 pyramid from the bricks
  - pile the bricks up into a pyramid
  - build a pyramid out of the bricks

# ======================================================================================
# The paper's scenes: cleaning the board
# ======================================================================================
- scene: clean-board
  expect: [[clean, board, eraser]]
  recorded: {openai: [openai_clean_fenced.json]}
  say:
  - wipe the board
- scene: clean-board
  expect: [[clean, board, eraser]]
  say:
  - clean the board
  - clean the whiteboard
  - wipe the writing off the board
  - erase the drawing on the whiteboard
  - use the eraser to clean the board
  - remove the ink from the board
  - clean the board with the eraser
  - wipe the whiteboard clean
  - erase the white board
  - scrub the board using the eraser
  - get rid of the scribbles on the board
  - erase the marker
  - wipe off the ink
  - please clean up the board
  - clean the marks off the white board
  - use the eraser to wipe the writing off the board
  - could you clean the board for me
  - erase everything written on the board
  - wipe away the drawings from the whiteboard
  - please wipe off the board
  - clean the board of ink
  - remove the writing
  - erase the text on the board with the eraser
  - wipe down the whiteboard using the eraser
  - I want all the ink off the whiteboard
  - clean up the scribbles
  - take the eraser and wipe the board
  - I want the board clean

# ======================================================================================
# Tabletop: red, green and blue blocks, a yellow bowl ("three")
# ======================================================================================
- scene: three
  expect: [[on, green_block, {one_of: *rb, var: x, distinct: t}], [on, {one_of: *rb, var: x, distinct: t}, {one_of: *rb, var: y, distinct: t}]]
  say:
  - tower of all three, green on top
  - a tower of the three blocks with green on top, please
- scene: stack
  expect: [[at, red_block, {one_of: *free_stack}]]
  say:
  - I'd like the red block on the table, not on top of the green block anymore
- scene: three
  expect: [[at, blue_block, {of: yellow_bowl, direction: above}]]
  say:
  - I'd like the blue one on the far side of the bowl
  - move the blue box so it sits just beyond the bowl
- scene: three
  expect: [[on, red_block, blue_block]]
  say:
  - put the red block on the blue block
  - stack the red block on top of the blue block
  - place the red one onto the blue one
  - pick up the red block and set it on the blue block
  - could you put the red block on top of the blue block?
  - I want the red block on the blue block
  - the red block should be on the blue one
  - move the red cube onto the blue cube
  - set the red block down on the blue block
  - put the red block on top of the blue
  - take the red block and put it on the blue block
  - red block on the blue block, please
- scene: three
  expect: [[on, green_block, red_block]]
  say:
  - put the green block on the red block
  - stack the green block on the red one
  - place the green cube on top of the red cube
  - put the green block on the block closest to you
- scene: three
  expect: [[in, green_block, yellow_bowl]]
  say:
  - put the green block in the yellow bowl
  - put the green block in the bowl
  - drop the green block into the yellow bowl
  - place the green one inside the bowl
  - put the block closest to the bowl in the bowl
  - the green block goes in the yellow bowl
  - move the green block to the yellow bowl
  - put the green block into the bowl on the left
  - put the leftmost block in the bowl
- scene: three
  expect: [[in, red_block, yellow_bowl], [in, green_block, yellow_bowl], [in, blue_block, yellow_bowl]]
  say:
  - put all the blocks in the yellow bowl
  - place every block into the bowl
  - put everything in the bowl
  - put the red, green and blue blocks in the yellow bowl
  - fill the yellow bowl with the blocks
  - pop all three cubes in the bowl
- scene: three
  expect: [[in, red_block, yellow_bowl]]
  say:
  - put the red block in the bowl and leave the others
  - put the red block in the yellow bowl and leave the rest where they are
  - leave the other blocks alone and put the red one in the bowl
- scene: three
  expect: [[in, red_block, yellow_bowl], [in, green_block, yellow_bowl]]
  say:
  - take the red and green blocks and put them all in the bowl
  - grab the red block and the green block and put them both in the bowl
  - put the red block in the bowl first and then the green block
- scene: three
  expect: [[in, {one_of: *rgb_pick, distinct: p}, yellow_bowl], [in, {one_of: *rgb_pick, distinct: p}, yellow_bowl]]
  say:
  - put any two blocks in the yellow bowl
  - put two of the blocks into the yellow bowl
  - drop a couple of blocks in the yellow bowl
  - put two blocks in the bowl
- scene: three
  expect: [[at, red_block, {one_of: *corners_three, distinct: c}], [at, green_block, {one_of: *corners_three, distinct: c}], [at, blue_block, {one_of: *corners_three, distinct: c}]]
  # The recorded replies offer all four corners: the bottom left one lies under the yellow
  # bowl's rim (a block set down there lands in the bowl), so they count as wrong groundings.
  recorded: {anthropic: [anthropic_corners_valid.json], openai: [openai_corners_valid.json]}
  say:
  - put the blocks in different corners
  - put each block in a different corner
  - move each block to its own corner of the table
  - place the three blocks in three different corners
  - put every block in a corner of its own
  - spread the blocks out over the corners
  - put the red, green and blue blocks in separate corners
- scene: three
  expect: [[at, red_block, {one_of: *corners_three, distinct: c}], [at, green_block, {one_of: *corners_three, distinct: c}]]
  say:
  - put the red and the green block in different corners
  - put the red block and the green block in two different corners
- scene: three
  expect: [[at, {one_of: *rgb_pick}, {one_of: *corners_three}]]
  say:
  - put a block in a corner
  - put any block in any corner
- scene: three
  expect: [[at, red_block, {one_of: *line_right_3, distinct: l}], [at, green_block, {one_of: *line_right_3, distinct: l}], [at, blue_block, {one_of: *line_right_3, distinct: l}]]
  say:
  - line up the blocks along the right side
  - line the blocks up along the right side of the table
  - put the blocks in a row along the right side
  - arrange the blocks in a line on the right side
  - align all the blocks along the right edge
  - make a row of the blocks along the right side
  - put the blocks in a line along the right side
- scene: three
  expect: [[at, red_block, {one_of: *line_top_3, distinct: l}], [at, green_block, {one_of: *line_top_3, distinct: l}], [at, blue_block, {one_of: *line_top_3, distinct: l}]]
  say:
  - line up the blocks along the top
  - put the blocks in a row along the top side of the table
  - arrange the blocks along the top side
- scene: three
  expect: [[on, blue_block, {one_of: *rg, var: x, distinct: t}], [on, {one_of: *rg, var: x, distinct: t}, {one_of: *rg, var: y, distinct: t}]]
  recorded: {anthropic: [anthropic_tower_valid.json], openai: [openai_tower_valid.json]}
  say:
  - stack all the blocks with the blue one on top
- scene: three
  expect: [[on, blue_block, {one_of: *rg, var: x, distinct: t}], [on, {one_of: *rg, var: x, distinct: t}, {one_of: *rg, var: y, distinct: t}]]
  say:
  - stack the blocks with the blue one on top
  - build a tower of all three blocks with the blue block at the top
  - make a stack of the blocks, the blue one on top
  - stack the blocks and put the blue block on top
  - build one tower out of the blocks and put the blue one on top
  - stack the three blocks with blue on top
  - I want the blocks stacked with the blue one on top
  - make a tower of the red, green and blue blocks, with the blue block at the top
- scene: three
  expect: [[on, {one_of: *gb, var: x, distinct: t}, {one_of: *gb, var: y, distinct: t}], [on, {one_of: *gb, var: y, distinct: t}, red_block]]
  say:
  - stack the blocks with the red one at the bottom
  - build a tower out of the blocks on top of the red block
  - stack the blocks on the red block
  - make a single stack of the blocks, the red one at the bottom
  - stack the blocks into one tower with the red block at the bottom
  - build a tower with the red block as the base
- scene: three
  expect: [[on, {one_of: *rgb_pick, var: x, distinct: t}, {one_of: *rgb_pick, var: y, distinct: t}], [on, {one_of: *rgb_pick, var: y, distinct: t}, {one_of: *rgb_pick, var: z, distinct: t}]]
  say:
  - stack the blocks
  - stack all the blocks
  - build a tower out of the three blocks
  - stack the blocks on top of each other
  - make one stack of all the blocks
  - pile up the blocks
  - put the blocks into a tower
  - build a tower
  - build a three block tower
- scene: three
  expect: [[on, {one_of: *rb, var: x, distinct: t}, {one_of: *rb, var: y, distinct: t}]]
  say:
  - stack the red and blue blocks
  - build a tower out of the red and blue blocks
  - stack the red block and the blue block on top of each other
- scene: three
  expect: [[on, red_block, green_block], [on, green_block, blue_block]]
  say:
  - stack the blocks so that red is on green and green is on blue
  - put the red block on the green block and the green block on the blue block
  - build a tower with the blue block at the bottom, the green one in the middle and the red one on top
  - stack the red block on the green block on the blue block
  - first put the green block on the blue block, then put the red block on the green block
  - put the green block on the blue block and then the red one on the green one
  - put the green block on the blue one, then put the red block on it
- scene: three
  expect: [[at, red_block, {of: yellow_bowl, direction: left}]]
  say:
  - put the red block to the left of the yellow bowl
  - move the red block left of the bowl
  - place the red block on the left side of the bowl
- scene: three
  expect: [[at, {one_of: *rgb_pick}, {of: yellow_bowl, direction: left, distance: a bit}]]
  say:
  - put any block a bit to the left of the yellow bowl
  - put a block slightly to the left of the bowl
  - place one block a little to the left of the bowl
- scene: three
  expect: [[at, blue_block, {of: green_block, direction: right, distance: 0.05}]]
  say:
  - put the blue block 5 cm to the right of the green block
  - move the blue block five centimeters to the right of the green one
  - place the blue block 50 mm right of the green block
- scene: three
  expect: [[at, red_block, {of: green_block, direction: below}]]
  say:
  - put the red block in front of the green block
  - place the red block below the green one
- scene: three
  expect: [[at, red_block, {of: green_block, direction: above}]]
  say:
  - put the red block behind the green block
  - put the red block above the green block
- scene: three
  expect: [[at, blue_block, {of: red_block, direction: above, distance: a lot}]]
  say:
  - put the blue block far behind the red block
  - put the blue block a lot above the red block
- scene: three
  expect: [[at, red_block, {one_of: [{of: green_block, direction: left, distance: a bit}, {of: green_block, direction: right, distance: a bit}, {of: green_block, direction: above, distance: a bit}, {of: green_block, direction: below, distance: a bit}]}]]
  say:
  - put the red block next to the green block
  - place the red block beside the green one
  - move the red block near the green block
  - put the red block close to the green block
- scene: three
  expect: [[at, red_block, [0.59, 0.015]]]
  say:
  - put the red block between the green and blue blocks
  - place the red block between the green block and the blue block
  - move the red block in between the green and the blue ones
- scene: three
  expect: [[at, red_block, [0.45, -0.07]]]
  say:
  - move the red block a bit to the left
  - shift the red block slightly to the left
  - push the red block 5 cm to the left
  - slide the red block a little bit left
- scene: three
  expect: [[at, green_block, [0.55, -0.02]]]
  say:
  - move the green block 10 cm to the right
  - move the green block ten centimeters right
  - shift the green one 100 mm to the right
- scene: three
  expect: [[at, green_block, middle]]
  say:
  - put the green block in the middle
  - move the green block to the center of the table
  - place the green block in the centre
  - put the green one at the middle of the table
  - the green block should be in the middle
- scene: three
  expect: [[at, blue_block, bottom right corner]]
  say:
  - move the blue block to the bottom right corner
  - put the blue block in the lower right corner
  - place the blue block at the bottom right of the table
  - put the blue block into the bottom-right corner
  - bring the blue block to the bottom right corner
- scene: three
  expect: [[at, red_block, top side]]
  say:
  - slide the red block over to the top side
  - put the red block at the top side of the table
  - move the red block to the top edge
  - put the red block at the top
- scene: three
  expect: [[at, red_block, top right corner], [at, blue_block, top left corner]]
  say:
  - put the red block in the top right corner and the blue block in the top left corner
  - move the red block to the top right corner, then move the blue block to the top left corner
  - first put the blue block in the upper left corner and then the red one in the upper right corner
- scene: three
  expect: [[on, {one_of: *gb}, red_block]]
  say:
  - put a block on the red block
  - put any block on top of the red one
  - put another block on the red block
- scene: three
  expect: [[on, red_block, {one_of: *gb}]]
  say:
  - put the red block on another block
  - put the red block on any other block
  - put the red block on a different block
- scene: three
  expect: [[in, red_block, yellow_bowl], [on, green_block, red_block]]
  say:
  - put the red block in the yellow bowl, then put the green block on it
  - first put the red block in the bowl and after that put the green block on top of it
  - put the red block in the bowl and the green block on the red block
- scene: three
  expect: [[in, red_block, yellow_bowl], [at, green_block, {of: yellow_bowl, direction: below}]]
  say:
  - put the red block in the bowl and the green block in front of the bowl
  - drop the red block in the yellow bowl, then put the green one in front of the bowl
- scene: three
  expect: [[at, red_block, {one_of: *free_three}]]
  say:
  - put the red block on the table
  - put the red block down on the table

# ======================================================================================
# Tabletop: four blocks and a yellow bowl ("four")
# ======================================================================================
- scene: four
  expect: [[in, red_block, yellow_bowl], [at, yellow_block, [0.45, -0.12]]]
  say:
  - put the red block in the bowl and put the yellow block where the red one used to be
  - put the red block in the bowl, then put the yellow block where the red block was
- scene: four
  expect: [[in, red_block, yellow_bowl]]
  say:
  - put whichever block is red into the bowl
- scene: four
  expect: [[on, {one_of: [red_block, green_block], distinct: t}, {one_of: [red_block, green_block], var: x, distinct: t}], [on, {one_of: [red_block, green_block], var: x, distinct: t}, blue_block]]
  say:
  - put the red block and the green block on the blue block, one on top of the other
  - put both the red and the green block on the blue block
- scene: four
  expect: [[in, yellow_block, yellow_bowl]]
  say:
  - put the block that matches the bowl in the bowl
- scene: no-bowls
  expect: [[on, red_block, yellow_block], [on, green_block, red_block]]
  say:
  - stack the red block on the yellow block, and then the green one on top of that
- scene: no-bowls
  expect: [[at, blue_block, top left corner]]
  say:
  - blue block, top-left corner
  - I'd like the blue block to end up in the back left corner
  - take the blue one and set it down in the corner at the top left
  - so, uh, put the blue box in the far left corner, please?
- scene: no-bowls
  expect: [[at, yellow_block, {of: red_block, direction: left}]]
  say:
  - set the yellow one down on the red block's left
- scene: no-bowls
  expect: [[at, green_block, bottom side]]
  say:
  - I'd like the green block moved down to the near edge of the table
  - set the green box at the bottom middle of the table
- scene: no-bowls
  expect: [[at, red_block, {one_of: *corners_all, distinct: c}], [at, green_block, {one_of: *corners_all, distinct: c}], [at, blue_block, {one_of: *corners_all, distinct: c}], [at, yellow_block, {one_of: *corners_all, distinct: c}]]
  say:
  - put each block in a different corner, it does not matter which goes where
- scene: no-bowls
  expect: [[at, red_block, {one_of: *line_right4, distinct: l}], [at, green_block, {one_of: *line_right4, distinct: l}], [at, blue_block, {one_of: *line_right4, distinct: l}], [at, yellow_block, {one_of: *line_right4, distinct: l}]]
  say:
  - I want the four blocks lined up along the right-hand side of the table
  - please put all the boxes in a line down the right side
- scene: no-bowls
  expect: [[at, red_block, top left corner], [at, green_block, top right corner], [at, blue_block, bottom left corner], [at, yellow_block, bottom right corner]]
  say:
  - move the red block to the top left corner, the green block to the top right, the blue block to the bottom left and the yellow block to the bottom right
- scene: four
  expect: [[on, red_block, green_block], [on, green_block, blue_block], [on, blue_block, yellow_block]]
  say:
  - "build a tower: yellow at the bottom, then blue, then green, then red"
  - build a tower with the yellow block at the bottom, then the blue one, then the green one and then the red one
- scene: four
  expect: [[on, green_block, red_block]]
  say:
  - build a tower with red at the bottom, then green
- scene: four
  expect: [[in, red_block, yellow_bowl]]
  say:
  - the bowl should have the red block in it
  - the bowl should contain the red block
  - ok so would you mind putting the reddish block in the bowl
  - how about dropping the red block into the bowl
  - chuck the red block in the bowl
- scene: four
  expect: [[on, red_block, green_block]]
  say:
  - the green block should have the red one on it
  - I want the green block to have the red block on top
- scene: four
  expect: [[in, red_block, yellow_bowl], [in, blue_block, yellow_bowl]]
  say:
  - put both the red and the blue blocks in the bowl
- scene: four
  expect: [[at, green_block, top side]]
  say:
  - move the green block to the far end of the table
  - put the green block at the back of the table
- scene: four
  expect: [[at, green_block, bottom side]]
  say:
  - move the green block to the near end of the table
- scene: four
  expect: [[on, blue_block, {one_of: [red_block, green_block, yellow_block], var: x, distinct: t}], [on, {one_of: [red_block, green_block, yellow_block], var: x, distinct: t}, {one_of: [red_block, green_block, yellow_block], var: y, distinct: t}], [on, {one_of: [red_block, green_block, yellow_block], var: y, distinct: t}, {one_of: [red_block, green_block, yellow_block], var: z, distinct: t}]]
  recorded: {openai: [openai_tower_missing_candidate.json, openai_tower_four_valid.json]}
  say:
  - stack all the blocks with the blue one on top
- scene: four
  expect: [[on, blue_block, {one_of: [red_block, green_block, yellow_block], var: x, distinct: t}], [on, {one_of: [red_block, green_block, yellow_block], var: x, distinct: t}, {one_of: [red_block, green_block, yellow_block], var: y, distinct: t}], [on, {one_of: [red_block, green_block, yellow_block], var: y, distinct: t}, {one_of: [red_block, green_block, yellow_block], var: z, distinct: t}]]
  say:
  - build a tower of all four blocks with the blue block at the top
  - stack every block, blue on top
  - make one tower out of all 4 blocks and put the blue one on top
- scene: four
  expect: [[on, blue_block, red_block], [on, yellow_block, blue_block]]
  say:
  - stack the blue block on the red block and the yellow block on the blue block
  - stack the blue block on the red block, then the yellow block on the blue block
- scene: four
  expect: [[on, {one_of: *rgby, var: x, distinct: t}, {one_of: *rgby, var: y, distinct: t}], [on, {one_of: *rgby, var: y, distinct: t}, {one_of: *rgby, var: z, distinct: t}]]
  say:
  - build a tower of three blocks
  - stack three of the blocks
  - make a three block stack
- scene: four
  expect: [[on, {one_of: *rgby, var: x, distinct: t}, {one_of: *rgby, var: y, distinct: t}]]
  say:
  - stack two blocks
  - put one block on another
- scene: four
  expect: [[in, red_block, yellow_bowl], [in, yellow_block, yellow_bowl]]
  say:
  - put the red and yellow blocks in the bowl
  - put the yellow block and the red block into the yellow bowl
- scene: four
  expect: [[at, red_block, {one_of: *line_top_4, distinct: l}], [at, green_block, {one_of: *line_top_4, distinct: l}], [at, blue_block, {one_of: *line_top_4, distinct: l}], [at, yellow_block, {one_of: *line_top_4, distinct: l}]]
  say:
  - line up the blocks along the top side
  - put all four blocks in a row along the top
  - arrange the blocks in a line along the top side of the table

# ======================================================================================
# Tabletop: matching colours (red, green, blue blocks and bowls)
# ======================================================================================
- scene: matching
  expect: [[at, red_block, [0.66, -0.02]], [at, blue_block, [0.42, -0.05]]]
  say:
  - swap the red and blue blocks
  - switch the red block with the blue one
  - exchange the positions of the red and blue blocks
  - make the red and blue blocks trade places
  - the red block and the blue block should swap places
- scene: matching
  expect: [[in, {one_of: [red_block, green_block]}, blue_bowl]]
  say:
  - put the red or the green block in the blue bowl
  - put either the red or the green block into the blue bowl
  - drop the red block or the green one in the blue bowl
- scene: matching
  expect: [[in, red_block, {one_of: [red_bowl, blue_bowl]}]]
  say:
  - put the red block in the red bowl or the blue bowl
  - put the red block in either the red or the blue bowl
- scene: matching
  refuse: "name the objects to choose between"
  say:
  - put the red or the red block in the blue bowl
- scene: matching
  expect: [[in, red_block, red_bowl], [in, green_block, green_bowl], [in, blue_block, blue_bowl]]
  recorded: {anthropic: [anthropic_matching_colours_valid.json], openai: [openai_matching_colours_valid.json]}
  say:
  - put each block in the bowl of its colour
- scene: matching
  expect: [[in, red_block, red_bowl], [in, green_block, green_bowl], [in, blue_block, blue_bowl]]
  say:
  - put each block in the bowl of the same colour
  - put the blocks in the bowls with matching colours
  - sort the blocks into the bowls by colour
  - place every block into the bowl that matches its colour
  - put every block in the matching bowl
  - match the blocks to the bowls by color
  - put the blocks into the bowls of their own colour
  - sort the blocks by colour
  - put each cube in the bowl with the same color
  - put the red block in the red bowl, the green block in the green bowl and the blue block in the blue bowl
  - put all the blocks in the corresponding bowls
  - sort the blocks into the bowls
- scene: matching
  expect: [[in, red_block, {one_of: [green_bowl, blue_bowl]}], [in, green_block, {one_of: [red_bowl, blue_bowl]}], [in, blue_block, {one_of: [red_bowl, green_bowl]}]]
  say:
  - put each block in a bowl of a different colour
  - put each block in a different coloured bowl
  - place every block in a bowl whose colour differs from the block's
  - put the blocks in mismatched bowls
  - put each block into a bowl of another colour
  - put every block in a bowl that does not match its colour
- scene: matching
  expect: [[in, red_block, {one_of: [green_bowl, blue_bowl], distinct: b}], [in, green_block, {one_of: [red_bowl, blue_bowl], distinct: b}], [in, blue_block, {one_of: [red_bowl, green_bowl], distinct: b}]]
  say:
  - put each block in a different bowl, never the one of its own colour
  - put every block into a bowl that does not match its colour, one block per bowl
- scene: matching
  expect: [[in, red_block, {one_of: [red_bowl, green_bowl, blue_bowl], distinct: b}], [in, green_block, {one_of: [red_bowl, green_bowl, blue_bowl], distinct: b}], [in, blue_block, {one_of: [red_bowl, green_bowl, blue_bowl], distinct: b}]]
  say:
  - put the blocks in different bowls
  - put each block in a different bowl
  - put one block in each bowl
  - put every block in a bowl of its own
- scene: matching
  expect: [[in, red_block, red_bowl]]
  say:
  - put the red block in the bowl of the same colour
  - put the red block in the red bowl
  - put the red block into its matching bowl
  - place the red one in the bowl that matches its color
  - put the red block in the same coloured bowl
- scene: matching
  expect: [[in, red_block, green_bowl], [in, blue_block, red_bowl]]
  say:
  - put the red block in the green bowl and the blue block in the red bowl
  - first put the red block in the green bowl, then put the blue block in the red bowl
- scene: matching
  expect: [[in, red_block, {one_of: [red_bowl, green_bowl, blue_bowl], var: b}], [in, green_block, {one_of: [red_bowl, green_bowl, blue_bowl], var: b}]]
  say:
  - put the red and green blocks in the same bowl
  - put the red block and the green block together in the same bowl
- scene: matching
  expect: [[in, {one_of: *rgb_pick}, blue_bowl]]
  say:
  - put a block in the blue bowl
  - put any block into the blue bowl
- scene: matching
  expect: [[in, green_block, red_bowl]]
  say:
  - put the green block in the bowl farthest from you
  - put the green block in the bowl that is furthest from the robot
- scene: matching
  expect: [[in, red_block, red_bowl], [in, blue_block, red_bowl]]
  say:
  - put the block closest to you and the blue block in the red bowl
- scene: matching
  expect: [[on, red_block, blue_bowl]]
  say:
  - put the red block on the blue bowl
  - set the red block down on top of the blue bowl

# ======================================================================================
# Tabletop: a stack (red on green), yellow and blue blocks, a blue bowl ("stack")
# ======================================================================================
- scene: stack
  expect: [[on, yellow_block, red_block], [on, blue_block, yellow_block]]
  say:
  - put the yellow block and then the blue block on top of the stack
  - put the yellow block and the blue block on top of the stack
- scene: stack
  expect: [[at, green_block, top right corner], [on, red_block, green_block]]
  say:
  - move the stack to the top right corner
- scene: stack
  expect: [[at, red_block, [0.58, -0.10]], [on, green_block, red_block]]
  say:
  - swap the red and green blocks
- scene: stack
  expect: [[at, red_block, {one_of: *free_stack}]]
  say:
  - unstack the red block and put it on the table
- scene: stack
  expect: [[on, yellow_block, green_block]]
  recorded: {anthropic: [anthropic_stack_valid.json], openai: [openai_stack_valid.json]}
  say:
  - put the yellow block on the green block
- scene: stack
  expect: [[on, yellow_block, green_block]]
  say:
  - stack the yellow block on the green one
  - place the yellow cube on top of the green cube
  - put the yellow block on the block under the red block
- scene: stack
  expect: [[at, red_block, {one_of: *free_stack}]]
  say:
  - take the red block off the green block
  - unstack the blocks
  - unstack the tower
  - put the red block on the table
  - take the red block off the stack
  - remove the red block from the green block
  - take apart the stack
- scene: stack
  expect: [[in, red_block, blue_bowl]]
  say:
  - put the block on the green block in the bowl
  - put the block that is on the green block into the bowl
  - put the top block of the stack in the blue bowl
  - put the stacked block in the bowl
  - put the red block in the blue bowl
- scene: stack
  expect: [[at, green_block, middle]]
  say:
  - put the block under the red block in the middle
  - move the green block to the middle
- scene: stack
  expect: [[in, yellow_block, blue_bowl], [in, blue_block, blue_bowl]]
  say:
  - put the yellow and blue blocks in the bowl
- scene: stack
  expect: [[in, yellow_block, blue_bowl], [in, blue_block, blue_bowl], [in, green_block, blue_bowl]]
  say:
  - put the blocks on the table in the bowl
  - put the blocks that are on the table into the blue bowl

# ======================================================================================
# Tabletop: six blocks, red / green / blue bowls ("six"), and the Sussman start ("sussman")
# ======================================================================================
- scene: six
  expect: [[in, {one_of: [red_block, green_block, blue_block, yellow_block, orange_block, purple_block], distinct: o}, red_bowl], [in, {one_of: [red_block, green_block, blue_block, yellow_block, orange_block, purple_block], distinct: o}, red_bowl], [in, {one_of: [red_block, green_block, blue_block, yellow_block, orange_block, purple_block], distinct: o}, green_bowl], [in, {one_of: [red_block, green_block, blue_block, yellow_block, orange_block, purple_block], distinct: o}, green_bowl], [in, {one_of: [red_block, green_block, blue_block, yellow_block, orange_block, purple_block], distinct: o}, blue_bowl], [in, {one_of: [red_block, green_block, blue_block, yellow_block, orange_block, purple_block], distinct: o}, blue_bowl]]
  say:
  - put two blocks in every bowl
  - place two of the blocks in each bowl
- scene: matching
  refuse: "2 in each of 3 bowls takes 6 objects, there are 3"
  say:
  - put two blocks in every bowl
- scene: six
  expect: [[in, red_block, red_bowl], [in, green_block, green_bowl], [in, blue_block, blue_bowl]]
  say:
  - put the red, green and blue blocks in the bowls of the same colour; yellow, orange and purple stay put
- scene: six
  expect: [[in, red_block, red_bowl], [in, green_block, green_bowl], [in, blue_block, blue_bowl]]
  say:
  - put the red, green and blue blocks in the bowls of the same colour
  - put the red block in the red bowl, the green one in the green bowl and the blue one in the blue bowl
  - sort the red, green and blue blocks into the bowls by colour
- scene: six
  expect: [[in, red_block, red_bowl]]
  say:
  - put the block closest to the red bowl into it
  - put the red block in the red bowl
- scene: six
  expect: [[in, yellow_block, blue_bowl], [in, orange_block, blue_bowl], [in, purple_block, blue_bowl]]
  say:
  - put the yellow, orange and purple blocks in the blue bowl
  - put every block except the red, green and blue ones in the blue bowl
- scene: six
  expect: [[in, red_block, blue_bowl]]
  say:
  - put the block closest to the red bowl in the blue bowl
  - put the red block into the blue bowl
  - put the block nearest the red bowl into the blue one
- scene: six
  expect: [[on, yellow_block, orange_block]]
  say:
  - put the yellow block on the orange block
  - stack the yellow one on top of the orange one
- scene: six
  expect: [[at, purple_block, bottom right corner]]
  say:
  - move the purple block to the bottom right corner
  - put the purple block in a free corner
  - put the purple block in any free corner
- scene: sussman
  expect: [[on, red_block, blue_block], [on, blue_block, green_block]]
  say:
  - put the red block on the blue block and the blue block on the green block
  - stack the blocks so that red is on blue and blue is on green
  - build a tower with the green block at the bottom, the blue one in the middle and the red one on top
  - first put the blue block on the green block, then put the red block on the blue block

# ======================================================================================
# Tabletop: four blocks, no bowl ("no-bowls")
# ======================================================================================
- scene: no-bowls
  expect: [[at, red_block, {one_of: *corners_all, distinct: c}], [at, green_block, {one_of: *corners_all, distinct: c}], [at, blue_block, {one_of: *corners_all, distinct: c}], [at, yellow_block, {one_of: *corners_all, distinct: c}]]
  say:
  - put the blocks in different corners
  - move each block to its own corner of the table
  - spread the blocks out so that there is one in every corner
  - put one block in each corner
  - put the four blocks in the four corners
  - put a block in every corner
  - put the blocks in the corners
- scene: no-bowls
  expect: [[at, red_block, {one_of: *line_left_4, distinct: l}], [at, green_block, {one_of: *line_left_4, distinct: l}], [at, blue_block, {one_of: *line_left_4, distinct: l}], [at, yellow_block, {one_of: *line_left_4, distinct: l}]]
  say:
  - line up the blocks along the left side
  - put the blocks in a row along the left edge of the table
- scene: no-bowls
  expect: [[at, red_block, {one_of: [top left corner, bottom left corner], distinct: c}], [at, blue_block, {one_of: [top left corner, bottom left corner], distinct: c}]]
  say:
  - put the red and blue blocks in the left corners
  - put the red block and the blue block in the two corners on the left
- scene: no-bowls
  expect: [[on, {one_of: *rgby, var: a, distinct: t}, {one_of: *rgby, var: b, distinct: t}], [on, {one_of: *rgby, var: b, distinct: t}, {one_of: *rgby, var: c, distinct: t}], [on, {one_of: *rgby, var: c, distinct: t}, {one_of: *rgby, var: d, distinct: t}], [at, {one_of: *rgby, var: d, distinct: t}, middle]]
  say:
  - stack all the blocks in the middle
  - build a tower of all four blocks in the middle of the table
  - stack the blocks at the center
- scene: no-bowls
  expect: [[on, yellow_block, {one_of: [red_block, green_block, blue_block], var: a, distinct: t}], [on, {one_of: [red_block, green_block, blue_block], var: a, distinct: t}, {one_of: [red_block, green_block, blue_block], var: b, distinct: t}], [on, {one_of: [red_block, green_block, blue_block], var: b, distinct: t}, {one_of: [red_block, green_block, blue_block], var: c, distinct: t}], [at, {one_of: [red_block, green_block, blue_block], var: c, distinct: t}, top left corner]]
  say:
  - stack all the blocks in the top left corner with the yellow one on top
  - build a tower of the blocks at the top left corner, yellow on top
- scene: no-bowls
  expect: [[at, red_block, top left corner], [at, green_block, top right corner], [at, blue_block, bottom left corner], [at, yellow_block, bottom right corner]]
  say:
  - put the red block in the top left corner, the green block in the top right corner, the blue block in the bottom left corner and the yellow block in the bottom right corner
- scene: no-bowls
  expect: [[at, red_block, bottom right corner]]
  say:
  - put the red block in the nearest corner
  - move the red block to the closest corner
  - put the red block in the corner closest to it
  - put the red block in the closest corner to it
- scene: no-bowls
  expect: [[at, red_block, top left corner]]
  say:
  - put the red block in the farthest corner
  - put the red block in the nearest corner to the green block
- scene: no-bowls
  expect: [[on, red_block, green_block], [on, blue_block, yellow_block]]
  say:
  - stack the red block on the green block and the blue block on the yellow block
  - stack the red one on the green one, and the blue one on the yellow one
  - put the red block on the green block and the blue block on the yellow block

# ======================================================================================
# Tabletop: blocks already in bowls ("in-bowls")
# ======================================================================================
- scene: in-bowls
  expect: [[in, red_block, green_bowl], [in, blue_block, red_bowl]]
  say:
  - swap the contents of the red bowl and the green bowl
- scene: in-bowls
  expect: [[at, red_block, {one_of: *free_inbowls}], [in, yellow_block, red_bowl]]
  say:
  - take the red block out of its bowl and put the yellow block in there instead
- scene: in-bowls
  expect: [[in, yellow_block, green_bowl]]
  say:
  - put the yellow block where the blue block was
- scene: in-bowls
  expect: [[in, yellow_block, green_bowl], [at, blue_block, {one_of: *free_inbowls}]]
  say:
  - put the yellow block in the green bowl, then take the blue block out of it
- scene: in-bowls
  expect: [[in, {one_of: [green_block, yellow_block, red_block, blue_block], distinct: o}, red_bowl], [in, {one_of: [green_block, yellow_block, red_block, blue_block], distinct: o}, red_bowl], [in, {one_of: [green_block, yellow_block, red_block, blue_block], distinct: o}, green_bowl], [in, {one_of: [green_block, yellow_block, red_block, blue_block], distinct: o}, green_bowl]]
  say:
  - put two blocks into each bowl   # two bowls, two blocks: still two in each, not one each
- scene: in-bowls
  expect: [[in, red_block, green_bowl], [in, blue_block, red_bowl]]
  say:
  - swap the red and blue blocks
  - swap the blocks in the red and green bowls
  - switch the blocks in the two bowls
  - exchange the red block with the blue one
  - swap the positions of the red block and the blue block
- scene: in-bowls
  refuse: "should name exactly two"
  say:
  - swap the blocks
  - swap the red block
- scene: in-bowls
  expect: [[at, red_block, {one_of: *free_inbowls}]]
  say:
  - take the red block out of the red bowl
  - remove the red block from the red bowl
  - take the red block out of its bowl
  - put the red block on the table
  - empty the red bowl
  - empty the red bowl onto the table
- scene: in-bowls
  expect: [[at, red_block, {one_of: *free_inbowls, distinct: p}], [at, blue_block, {one_of: *free_inbowls, distinct: p}]]
  say:
  - take the blocks out of the bowls
  - take all the blocks out of the bowls
  - empty the bowls
  - empty all the bowls
- scene: in-bowls
  expect: [[in, blue_block, red_bowl]]
  say:
  - put the block that is in the green bowl into the red bowl
  - move the block in the green bowl to the red bowl
  - empty the green bowl into the red bowl
  - put the blue block in the red bowl
  - put the block from the green bowl into the red bowl
- scene: in-bowls
  expect: [[on, red_block, green_block]]
  say:
  - put the block in the red bowl on the green block
  - take the red block out of the bowl and put it on the green block
  - put the red block on the green one
  - place the red block atop the green block
  - put the red block onto the top of the green one
- scene: in-bowls
  expect: [[in, green_block, red_bowl], [in, yellow_block, red_bowl]]
  say:
  - put the blocks on the table in the red bowl
  - put the blocks that are not in a bowl into the red bowl
  - put the green and yellow blocks in the bowl with the red block
  - put the green and yellow blocks in the bowl that has the red block in it
- scene: in-bowls
  expect: [[in, yellow_block, green_bowl]]
  say:
  - put the yellow block in the bowl with the blue block
  - put the yellow block in the bowl containing the blue block
  - put the yellow block in the same bowl as the blue block
  - put the yellow block into the same bowl as the blue one
  - put the yellow block in the green bowl

# ======================================================================================
# Tabletop: a tower of three, a yellow block and bowl ("tower")
# ======================================================================================
- scene: tower
  expect: [[at, yellow_block, {one_of: [{of: blue_block, direction: left, distance: a bit}, {of: blue_block, direction: right, distance: a bit}, {of: blue_block, direction: above, distance: a bit}, {of: blue_block, direction: below, distance: a bit}]}]]
  say:
  - I'd be very grateful if you could move the yellow block next to the tower
- scene: tower
  expect: [[at, green_block, {one_of: *free_stack, distinct: p}], [at, red_block, {one_of: *free_stack, distinct: p}]]
  say:
  - take the tower apart and put each block on the table
- scene: tower
  expect: [[at, blue_block, middle], [on, green_block, blue_block], [on, red_block, green_block]]
  say:
  - relocate the entire tower to the middle of the table, preserving the stacking order
- scene: tower
  expect: [[on, yellow_block, red_block]]
  say:
  - add the yellow block to the top of the tower
- scene: tower
  expect: [[in, red_block, yellow_bowl], [in, green_block, yellow_bowl]]
  say:
  - put the top two blocks of the tower in the bowl
- scene: tower
  expect: [[in, green_block, yellow_bowl]]
  say:
  - put the middle block of the tower in the bowl
- scene: no-bowls
  expect: [[on, {one_of: *rgby, var: a, distinct: t}, {one_of: *rgby, var: b, distinct: t}], [on, {one_of: *rgby, var: b, distinct: t}, {one_of: *rgby, var: c, distinct: t}], [on, {one_of: *rgby, var: c, distinct: t}, {one_of: *rgby, var: d, distinct: t}]]
  say:
  - stack them all
- scene: six
  expect: [[in, red_block, blue_bowl]]
  say:
  - put anything red into the blue bowl
- scene: tower
  expect: [[in, red_block, yellow_bowl]]
  say:
  - take the top block of the tower and put it in the bowl
  - put the block on top of the tower in the bowl
  - put the top block in the bowl
  - put the highest block in the bowl
  - put the topmost block of the stack into the yellow bowl
- scene: tower
  expect: [[at, red_block, {one_of: *free_stack, distinct: p}], [at, green_block, {one_of: *free_stack, distinct: p}]]
  say:
  - unstack the tower
  - unstack the blocks
  - take the tower apart
  - take apart the tower
- scene: tower
  expect: [[on, yellow_block, red_block]]
  say:
  - put the yellow block on the tower
  - put the yellow block on top of the tower
  - add the yellow block to the tower
  - add the yellow block to the stack
  - stack the yellow block on the tower
  - put the yellow block on the highest block

- scene: tower
  expect: [[at, blue_block, bottom left corner], [on, green_block, blue_block], [on, red_block, green_block]]
  say:
  - move the tower to the bottom left corner
  - put the tower in the bottom left corner
  - carry the whole stack over to the bottom left corner
- scene: tower
  expect: [[in, blue_block, yellow_bowl], [on, green_block, blue_block], [on, red_block, green_block]]
  say:
  - put the tower in the bowl
- scene: tower
  expect: [[on, red_block, blue_block], [on, green_block, red_block]]
  say:
  - swap the red and green blocks
  - swap the red and green blocks in the tower
  - the red block and the green block should trade places
- scene: tower
  refuse: "green_block stands on blue_block"
  say:
  - swap the blue and yellow blocks
- scene: tower
  expect: [[at, green_block, {one_of: *free_stack, distinct: p}], [in, red_block, yellow_bowl]]
  say:
  - unstack the tower and put the red block in the bowl

# ======================================================================================
# Tabletop: blocks, bricks, a cylinder and a red bowl ("mixed")
# ======================================================================================
- scene: mixed
  expect: [[in, red_block, red_bowl], [in, blue_block, red_bowl], [in, brick_0, red_bowl], [in, brick_1, red_bowl], [in, yellow_cylinder, red_bowl]]
  say:
  - put everything in the bowl
  - put all the objects in the red bowl
  - put every item into the bowl
- scene: mixed
  expect: [[in, red_block, red_bowl], [in, blue_block, red_bowl]]
  say:
  - put all the blocks in the bowl
  - put the blocks in the red bowl
  - put every cube in the bowl
  - put everything except the bricks and the cylinder in the bowl
- scene: mixed
  expect: [[in, yellow_cylinder, red_bowl]]
  say:
  - put the cylinder in the bowl
  - drop the yellow cylinder into the red bowl
  - put the yellow one in the bowl
- scene: mixed
  expect: [[on, blue_block, brick_1]]
  say:
  - put the blue block on the brick closest to it
  - put the blue block on the brick on the left
  - stack the blue block on the leftmost brick
- scene: mixed
  expect: [[at, red_block, top left corner]]
  say:
  - move the red block to the top left corner
  - put the red cube in the upper left corner

# ======================================================================================
# Refusals: words the lexicon does not know (named in the reason)
# ======================================================================================
- scene: pick-place
  refuse: "unknown word 'crate'"
  say: [put the red block in the crate]
- scene: pick-place
  refuse: "'the box' is ambiguous"  # a box is a cube here ("the red box"), so which one?
  say: [put the red block in the box]
- scene: pick-place
  refuse: "unknown word 'blok' \\(did you mean 'block'\\?\\)"
  say: [put the red blok in the bowl]
- scene: six
  refuse: "no object is in 'the red bowl'"
  say: [empty the red bowl]
- scene: six
  refuse: "no bowl is holding 'the green block'"
  say: [put the red block in the same bowl as the green block]
- scene: pick-place
  refuse: "unknown word 'sing'"
  say: [sing a song]
- scene: pick-place
  refuse: "unknown word 'fluffy'"
  say: [put the fluffy block in the bowl]
- scene: three
  refuse: "unknown word 'sun-coloured'"
  say: [put the red block in the sun-coloured bowl]
- scene: three
  refuse: "unknown word 'grass-coloured'"
  say: [put the grass-coloured block in the bowl]
- scene: three
  refuse: "unknown word 'juggle'"
  say: [juggle the blocks]
- scene: three
  refuse: "unknown word 'drawer'"
  say: [put the red block in the drawer]
- scene: three
  refuse: "unknown word 'paint'"
  say: [paint the red block blue]
- scene: three
  refuse: "unknown word 'shelf'"
  say: [put the red block on the shelf]
- scene: three
  refuse: "unknown word 'give'"
  say: [give me the red block]
- scene: three
  refuse: "unknown word 'rotate'"
  say: [rotate the red block by ninety degrees]
- scene: three
  refuse: "unknown word 'upside'"
  say: [put the blue block upside down]
- scene: three
  refuse: "unknown word 'hide'"
  say: [hide the red block under the bowl]
- scene: clean-board
  refuse: "unknown word 'sponge'"
  say: [clean the board with the sponge]
- scene: three
  refuse: "unknown word 'wall'"
  say: [throw the blocks at the wall]
- scene: three
  refuse: "unknown word 'dance'"
  say: [dance]
- scene: pick-place
  refuse: "unknown word 'spin'"
  say: [spin the bowl around]

# ======================================================================================
# Refusals: objects or places the scene does not have
# ======================================================================================
- scene: pick-place
  refuse: "no purple block"
  say:
  - put the purple block in the bowl
  - move every block except the purple one into the bowl
- scene: pick-place
  refuse: "no green bowl"
  say: [put the red block in the green bowl]
- scene: three
  refuse: "no yellow block"
  say: [put the red block on the yellow block, put the yellow block in the bowl]
- scene: three
  refuse: "pyramid_area"
  say: [build a pyramid]
- scene: three
  refuse: "no board"
  say: [clean the board, wipe the writing off the whiteboard]
- scene: no-bowls
  refuse: "no bowl"
  say: [put the red block in the bowl, put all the blocks in a bowl]
- scene: three
  refuse: "no cylinder"
  say: [put the cylinder in the bowl]
- scene: three
  refuse: "no brick"
  say: [put the brick in the bowl]
- scene: pick-place
  refuse: "no eraser|no board"
  say: [use the eraser to wipe the board]
- scene: in-bowls
  refuse: "no bowl is empty|no .*bowl.* fits|no empty"
  say: [put the green block in the empty bowl]

# ======================================================================================
# Refusals: ambiguous references
# ======================================================================================
- scene: pick-place
  refuse: "ambiguous"
  say:
  - put the block in the bowl
  - move the cube into the bowl
- scene: pick-place-dupes
  refuse: "ambiguous"
  say: [put the red block in the bowl]
- scene: three
  refuse: "ambiguous"
  say:
  - move the block to the top left corner
  - put the block on the red block
- scene: matching
  refuse: "ambiguous"
  say:
  - put the red block in the bowl
  - put the blocks in the bowl
- scene: three
  refuse: "which .*corner"
  say:
  - put the red block in the corner
  - put the red block in the top corner
  - move the green block to the left corner
- scene: tower
  refuse: "ambiguous"
  say: [put the bottom block in the middle]
- scene: two-greens
  expect: [[on, {one_of: [green_block, green_block_2], distinct: s}, {one_of: [green_block, green_block_2], distinct: s}]]
  say:
  - put one green block on the other
  - stack one green block on top of the other one
- scene: two-greens
  expect: [[on, red_block, {one_of: [green_block, green_block_2]}]]
  say:
  - stack the red block on a green block
- scene: two-greens
  refuse: "ambiguous"
  say: [put the green block on the red block]
- scene: mixed
  refuse: "ambiguous"
  say: [put the blue block on the brick]

# ======================================================================================
# Refusals: impossible or contradictory requests
# ======================================================================================
- scene: three
  refuse: "cannot be on itself"
  say:
  - put the red block on itself
  - stack the red block on top of the red block
- scene: no-bowls
  refuse: "cannot go in 2 different corners"
  say:
  - put four blocks in two different corners
  - put the four blocks in two different corners
- scene: four
  refuse: "cannot go in|only 2 values|must all differ"
  recorded: {openai: [openai_corners_four_in_two.json, openai_corners_refusal.json]}
  say: [put the four blocks in different corners on the left]
- scene: three
  refuse: "cannot be carried"
  say:
  - stack the bowl on the red block
  - put the yellow bowl on the green block
  - put the bowl in the corner
- scene: three
  refuse: "cannot both"
  say:
  - put the red block in the bowl, then put the red block on the blue block
  - put the red block in the top left corner and then put it in the bottom right corner
- scene: three
  refuse: "one place holds one object|cannot all stand"
  say:
  - put the red and blue blocks in the top left corner
  - put all the blocks in the middle
- scene: three
  # a block holds one block on top, so two put on it stand one on the other: a tower on it
  expect: [[on, {one_of: [red_block, green_block], distinct: t}, {one_of: [red_block, green_block], var: x, distinct: t}], [on, {one_of: [red_block, green_block], var: x, distinct: t}, blue_block]]
  say: [put the red and green blocks on the blue block]
- scene: three
  refuse: "asked for 5"
  say: [put five blocks in the bowl]
- scene: three
  refuse: "needs two"
  say: [put both blocks in the bowl]
- scene: three
  refuse: "same size"
  say:
  - stack the blocks from largest to smallest
  - put the biggest block in the bowl
  - put the smallest block on the red one
- scene: pick-place
  refuse: "nothing is left"
  say:
  - move every block except the red green and blue ones into the bowl
  - put every block except the red, green and blue ones in the bowl
- scene: pyramid-flat
  refuse: "only the 3-2-1"
  say: [build a 4-3-2-1 pyramid]
- scene: pyramid-flat
  refuse: "colour"
  say: [build a pyramid from the red bricks]
- scene: pyramid-few
  refuse: "needs 6 more bricks"
  say: [build a pyramid, stack the bricks into a pyramid]
- scene: pyramid-flat
  refuse: "takes 6 bricks"
  say: [build a pyramid out of four bricks]
- scene: mixed
  refuse: "built from bricks"
  say: [build a pyramid out of the blocks]
- scene: three
  refuse: "not a container"
  say: [put the red block in the red block, put the green block inside the blue block]
- scene: three
  refuse: "which side"
  say: [line up the blocks, put the blocks in a row]
- scene: three
  refuse: "not every corner is free|takes 4 objects"
  say: [put a block in each corner, spread the blocks out so that there is one in every corner]
- scene: clean-board
  refuse: "only clean the board, not the table"
  say: [clean the table]
- scene: clean-board
  refuse: "not ink of one colour"
  say: [wipe the red ink off the board]
- scene: clean-board
  refuse: "only wipe the board with the eraser|only clean the board"
  say: [clean the eraser]
- scene: three
  refuse: "covered"
  say: [move the red block to the bottom left corner]
- scene: three
  refuse: "nothing is stacked"
  say: [unstack the blocks]
- scene: in-bowls
  refuse: "not in or on"
  say: [take the green block out of the red bowl]
- scene: three
  refuse: "where you are"
  say: [put the block closest to me in the bowl]
- scene: three
  refuse: "counted from where"
  say: [put the second block in the bowl]
- scene: three
  refuse: "how many"
  say: [put some blocks in the bowl, put a few blocks in the bowl]
- scene: three
  refuse: "destination|where should"
  say: [put the red block, pick up the red block]
- scene: three
  refuse: "one task per command"
  say: [put the red block in the bowl and build a pyramid]
- scene: three
  refuse: "nothing to do"
  say:
  - leave the red block where it is
  - don't touch the blocks
- scene: three
  refuse: "both to be moved and to be left"
  say: [put the red block in the bowl but leave the red block where it is]

# ======================================================================================
# Questions: "how many" is answered from the scene (nothing moves), others refused
# ======================================================================================
- scene: three
  refuse: "there are 3 blocks"
  say:
  - how many blocks are there?
  - count the blocks
  - how many blocks do you see?
  - how many cubes are on the table?
- scene: matching
  refuse: "there are 3 bowls"
  say:
  - how many bowls are there?
- scene: in-bowls
  refuse: "there are 2 blocks"
  say:
  - how many blocks are in the bowls?
  - how many blocks are in a bowl?
- scene: in-bowls
  refuse: "there is 1 block: red_block"
  say:
  - how many blocks are in the red bowl?
- scene: three
  refuse: "there are no purple blocks"
  say:
  - how many purple blocks are there?
- scene: three
  refuse: "is a question"
  say:
  - where is the red block?
  - is the red block in the bowl?
  - what colour is the bowl?
  - which block is closest to you?
  - can I see the blocks?
  - does the bowl have a block in it?

# ======================================================================================
# Round 5: spoken forms (contractions typed without the apostrophe, greetings, "if that's
# ok", "doesn't matter which", a long word one typo off), "all but", "the reds", "that
# same bowl", "the one on top", "on top" of the stack being built or standing, "so (that)"
# states, and reversing a tower
# ======================================================================================
- scene: tower
  expect: [[on, green_block, red_block], [on, blue_block, green_block]]
  say:
  - reverse the tower
  - flip the tower upside down
  - turn the tower upside down
  - rebuild the tower in reverse order
  - reverse the order of the blocks in the tower
  - could you flip the tower upside down, so the red one's at the bottom and blue's on top
  - reverse the tower so that red is at the bottom
- scene: tower
  refuse: "cannot both go on"
  say:
  - reverse the tower so that green is on top
- scene: four
  refuse: "no tower"
  say:
  - reverse the tower
- scene: stack
  refuse: "reverse which tower"
  say:
  - invert the red block
- scene: tower
  expect: [[at, green_block, {one_of: *free_stack, distinct: p}], [at, red_block, {one_of: *free_stack, distinct: p}]]
  say:
  - take the whole tower apart so every block is sitting on the table
  - Take the tower apart so every block sits directly on the table.
- scene: stack
  expect: [[in, red_block, blue_bowl]]
  say:
  - go ahead and put the one on top in the blue bowl
  - put the block on top in the blue bowl
- scene: stack
  expect: [[on, yellow_block, red_block]]
  say:
  - put the yellow block on top
- scene: four
  expect: [[on, red_block, green_block], [on, blue_block, red_block]]
  say:
  - put the red block on top of the green block and the blue one on top
  - put the red block on the green block, then put the blue one on top
- scene: three
  refuse: "top of what"
  say:
  - put the red block on top
- scene: matching
  expect: [[in, red_block, blue_bowl], [in, green_block, blue_bowl]]
  say:
  - put the red block in the bowl at the bottom left corner, then move the green one into that same bowl
  - put the red block in the blue bowl and the green block in the same bowl
- scene: six
  expect: [[in, red_block, red_bowl], [in, green_block, red_bowl], [in, blue_block, red_bowl], [in, orange_block, red_bowl]]
  say:
  - put all but the purple and the yellow block into the red bowl
  - put all except the purple and the yellow block into the red bowl
- scene: pick-place-dupes
  expect: [[in, blue_block, bowl]]
  say:
  - just the blue block in the bowl, leave the reds where they are
- scene: in-bowls
  expect: [[on, red_block, yellow_block]]
  say:
  - take out whatever's in the red bowl and put it on the yellow block
  - take out whatever is in the red bowl and put it on the yellow block
- scene: sussman
  expect: [[on, red_block, blue_block], [on, blue_block, green_block]]
  say:
  - I want red sitting on blue and blue sitting on green
  - I would like the red block resting on the blue one and the blue one standing on the green one
- scene: pick-place
  expect: [[on, green_block, blue_block], [on, red_block, green_block]]
  say:
  - I'd love it if the green block ended up sitting on the blue one, and after that put the red one on top of the green
- scene: pick-place-5
  expect: [[on, orange_block, yellow_block], [on, red_block, orange_block]]
  say:
  - could ya stack the orange block on the yellow one and then put the red on top of the orange
- scene: three
  expect: [[on, green_block, red_block], [on, red_block, blue_block]]
  say:
  - hiya, could you grab all three blocks and stack them, blue on the botom, red in the middle and green on top
- scene: three
  expect: [[in, green_block, yellow_bowl]]
  say:
  - put the block thats closest to the bowl into the bowl
- scene: four
  expect: [[at, green_block, bottom right corner], [at, red_block, top left corner]]
  say:
  - I'd like the green block in the bottom right corner and the red one in the top left corner, if thats ok
  - I'd like the green block in the bottom right corner and the red one in the top left corner if you don't mind
- scene: no-bowls
  expect: [[on, {one_of: *rgby, var: a, distinct: t}, {one_of: *rgby, var: b, distinct: t}], [on, {one_of: *rgby, var: b, distinct: t}, {one_of: *rgby, var: c, distinct: t}], [on, {one_of: *rgby, var: c, distinct: t}, {one_of: *rgby, var: d, distinct: t}]]
  say:
  - stack all four blocks, doesnt matter the order
  - can you stack all four blocks into one tower i dont care about the order
- scene: mixed
  expect: [[in, brick_0, red_bowl], [in, brick_1, red_bowl], [in, red_block, red_bowl]]
  say:
  - pop both of the flat bricks into the bowl, and after that the red block too
- scene: in-bowls
  expect: [[at, blue_block, {one_of: *free_inbowls, distinct: p}], [at, red_block, {one_of: *free_inbowls, distinct: p}]]
  say:
  - empty both bowls onto the table, cheers
- scene: pick-place-5
  expect: [[in, red_block, bowl], [in, orange_block, bowl], [in, yellow_block, bowl]]
  say:
  - Place the warm-coloured blocks in the bowl and leave the cool-coloured ones where they are.
- scene: pick-place-5
  expect: [[in, red_block, bowl], [in, yellow_block, bowl], [in, blue_block, bowl]]
  say:
  - Move only the primary-coloured boxes into the container.
- scene: six
  expect: [[in, green_block, blue_bowl], [in, orange_block, blue_bowl], [in, purple_block, blue_bowl]]
  say:
  - Transfer the secondary-coloured blocks into the dish at the top right.
- scene: six
  expect: [[in, red_block, green_bowl], [in, orange_block, green_bowl], [in, yellow_block, green_bowl]]
  say:
  - put every block that is not cool in the green bowl
- scene: pick-place
  refuse: "there is no warm bowl"
  say:
  - put the red block in the warm bowl
- scene: pick-place-5
  expect: [[at, blue_block, {along: bottom side, index: 0, count: 5}], [at, green_block, {along: bottom side, index: 1, count: 5}], [at, yellow_block, {along: bottom side, index: 2, count: 5}], [at, orange_block, {along: bottom side, index: 3, count: 5}], [at, red_block, {along: bottom side, index: 4, count: 5}]]
  say:
  - line up the red, orange, yellow, green and blue blocks along the bottom side from left to right
  - Arrange all five cubes in a line along the bottom edge of the table, from left to right, red, orange, yellow, green, blue.
  - put the blocks in a row along the bottom side, from right to left, blue, green, yellow, orange, red
  - line up the five blocks in a row along the front edge, red, orange, yellow, green, blue from left to right
- scene: three
  refuse: "runs bottom to top"
  say:
  - line up the red, green and blue blocks along the right side from left to right
- scene: matching
  expect: [[at, green_block, bottom right corner]]
  say:
  - move the green block to the free corner
  - Move the green block to the only corner that has no bowl.
  - move the green block to the corner without a bowl
- scene: two-greens
  expect: [[at, {one_of: [green_block, green_block_2], distinct: g}, top left corner], [at, {one_of: [green_block, green_block_2], distinct: g}, top right corner], [at, red_block, middle]]
  say:
  - Place one green cube in the top left corner and the other in the top right corner, with the red cube in the middle of the table.
- scene: pick-place-dupes
  expect: [[in, {one_of: [red_block, red_block_2], distinct: r}, bowl], [on, blue_block, {one_of: [red_block, red_block_2], distinct: r}]]
  say:
  - Drop one of the red cubes into the bowl and put the blue cube on top of the other red cube.
- scene: two-greens
  expect: [[on, {one_of: [green_block, green_block_2], var: a, distinct: t}, {one_of: [green_block, green_block_2], var: b, distinct: t}], [on, red_block, {one_of: [green_block, green_block_2], var: a, distinct: t}]]
  say:
  - put the two green blocks on top of each other and then the red one on top
  - stack the green blocks and put the red one on top
- scene: four
  expect: [[in, yellow_block, yellow_bowl]]
  say:
  - Put the block that matches the bowl's colour into the bowl.
- scene: pyramid-flat
  expect: pyramid
  say:
  - Build a pyramid out of the six bricks at the marked spot.
  - build a pyramid with three bricks on the bottom, two in the middle and one at the peak
- scene: no-bowls
  expect: [[on, green_block, red_block], [on, yellow_block, blue_block]]
  say:
  - "Build two towers of two: green on red, and yellow on blue."
  - build two towers, green on red and yellow on blue
  - "make two stacks: the green block on the red one and the yellow block on the blue one"
- scene: no-bowls
  refuse: "2 towers of 3 were asked for"
  say:
  - "build two towers of three: green on red, and yellow on blue"
- scene: no-bowls
  refuse: "towers of which objects"
  say:
  - build two towers
- scene: four
  expect: [[in, red_block, yellow_bowl], [at, blue_block, {of: yellow_bowl, direction: below}]]
  say:
  - If the bowl is empty, put the red block in it; after that, set the blue block in front of the bowl.
- scene: in-bowls
  expect: [[at, blue_block, {of: green_bowl, direction: right}]]
  say:
  - If there is a block in the green bowl, take it out and put it to the right of that bowl.
- scene: in-bowls
  refuse: "'if the red bowl is empty' does not hold"
  say:
  - if the red bowl is empty, put the green block in it
- scene: in-bowls
  expect: [[on, green_block, yellow_block]]
  say:
  - if there is nothing in the red bowl, put the yellow block in it, then put the green block on the yellow block
  - if the red bowl is empty, put the yellow block in it, then put the green block on the yellow block
- scene: in-bowls
  expect: [[in, yellow_block, green_bowl]]
  say:
  - if the red block is in the red bowl, put the yellow block in the green bowl
- scene: in-bowls
  refuse: "does not hold"
  say:
  - if the red block is not in the red bowl, put the yellow block in the green bowl
  - if there is a purple block in a bowl, put it on the table
- scene: three
  expect: [[in, red_block, yellow_bowl]]
  say:
  - uh, so, like... put the red block in the bowl, i guess
  - mmm put the red block in the bowl, thank you very much in advance
  - "Goal: the red block is inside the yellow bowl. All other objects remain where they are."
  - "the final state should be: red block in the yellow bowl"
- scene: no-bowls
  expect: [[at, green_block, {one_of: [{of: red_block, direction: left, distance: a bit}, {of: red_block, direction: right, distance: a bit}, {of: red_block, direction: above, distance: a bit}, {of: red_block, direction: below, distance: a bit}]}]]
  say:
  - put the block closest to the yellow block next to the red block
- scene: no-bowls
  expect: [[on, green_block, yellow_block]]
  say:
  - put the block closest to the yellow block on top of it
- scene: four
  expect: [[in, yellow_block, yellow_bowl]]
  say:
  - If the yellow block is already in the bowl, do nothing; otherwise, put it in the bowl.
  - if the yellow block is not in the bowl, put it in the bowl
- scene: four
  expect: [[at, red_block, {of: yellow_bowl, direction: below}]]
  say:
  - Place the red block directly in front of the yellow bowl, so that it is between the bowl and the robot.
- scene: matching
  expect: [[at, green_block, {of: green_bowl, direction: above}]]
  say:
  - Place the green block behind the green bowl, on the side of the bowl farther from the robot.
- scene: six
  expect: [[on, green_block, red_block], [on, blue_block, yellow_block], [on, purple_block, orange_block]]
  say:
  - "Build three towers of two blocks each: green on red, blue on yellow, purple on orange."
- scene: six
  expect: [[in, red_block, red_bowl], [in, green_block, green_bowl], [in, blue_block, blue_bowl]]
  say:
  - Put the red, green and blue blocks in the bowls of matching colour; the yellow, orange and purple blocks should stay where they are.
- scene: sussman
  expect: [[on, red_block, green_block], [on, green_block, blue_block]]
  say:
  - "Goal: a single tower in which the red block is on the green block and the green block is on the blue block."
- scene: sussman
  expect: [[on, orange_block, green_block]]
  say:
  - Place the orange block on the green block, making the stack three blocks high.
- scene: no-bowls
  expect: [[on, red_block, green_block], [on, blue_block, yellow_block]]
  say:
  - "Stack the blocks into two towers of two: red on green and blue on yellow."
- scene: no-bowls
  expect: [[at, green_block, middle]]
  say:
  - Move the green block to the centre of the table; no other block should be moved.
- scene: in-bowls
  expect: [[on, green_block, red_block]]
  say:
  - Put the green block into the red bowl, on top of the red block.
- scene: matching
  expect: [[in, blue_block, red_bowl], [on, green_block, red_block]]
  say:
  - "The final state should be: the blue block in the red bowl, and the green block stacked on the red block on the table."
- scene: three
  expect: [[in, green_block, yellow_bowl]]
  say:
  - um i need you to put the blue block in the bowl no wait the green one
  - put the blue block, i mean the green block, in the bowl
- scene: four
  expect: [[on, blue_block, green_block]]
  say:
  - stack the blue block on the red block actually no put it on the green block
- scene: three
  expect: [[in, red_block, yellow_bowl], [on, blue_block, red_block]]
  say:
  - put the red block in the bowl, then stack the blue block on the green block actually no put it on the red block
- scene: matching
  expect: [[in, blue_block, red_bowl]]
  say:
  - the blue one goes in the green bowl wait no in the red bowl sorry
  - put the blue block in the green bowl, sorry, the red bowl
- scene: four
  expect: [[in, red_block, yellow_bowl]]
  say:
  - pack the red block into the yellow bowl
- scene: four
  expect: [[in, yellow_block, yellow_bowl]]
  say:
  - can you put the yellow block in the yellow bowl since they match
  - put the yellow block in the yellow bowl without touching the red block
- scene: six
  expect: [[in, red_block, blue_bowl], [in, blue_block, red_bowl], [on, green_block, yellow_block]]
  say:
  - "rearrange to this: red block in the blue bowl, blue block in the red bowl, green block on the yellow block"
- scene: six
  expect: [[in, orange_block, green_bowl], [in, purple_block, blue_bowl], [in, yellow_block, red_bowl]]
  say:
  - "follow this order: orange block into the green bowl, purple block into the blue bowl, then yellow block into the red bowl"
- scene: six
  expect: [[in, red_block, red_bowl], [in, green_block, green_bowl], [in, blue_block, blue_bowl]]
  say:
  - put every block into the bowl of its colour
  - sort the blocks by colour
- scene: sussman
  expect: [[in, red_block, red_bowl], [in, green_block, green_bowl], [in, blue_block, blue_bowl]]
  say:
  - put the blocks in the bowls with matching colors
- scene: six
  refuse: "no bowl of orange_block's colour"
  say:
  - put the red and orange blocks in the bowls of their colour
- scene: tower
  refuse: "which is to stay where it is"
  say:
  - put the blue block on the red block without moving anything else
  - put the blue block in the bowl but leave the red block alone
- scene: tower
  expect: [[in, red_block, yellow_bowl]]
  say:
  - take the red block off the top and put it in the bowl
- scene: three
  expect: [[at, red_block, top side]]
  say:
  - so i want the red one moved to the back of the table you know far away from you
- scene: tower
  expect: [[on, green_block, yellow_block]]
  say:
  - move the middle block onto the yellow block
- scene: three
  expect: [[at, blue_block, top left corner]]
  say:
  - move the blu block to the top left corner
- scene: four
  expect: [[in, green_block, yellow_bowl]]
  say:
  - if the green block is on the table, put it in the bowl; otherwise leave it
- scene: stack
  expect: [[on, green_block, blue_block], [on, red_block, green_block]]
  say:
  - I want blue on the bottom, then green, then red on top
  - 1. Place the green block on the blue block. 2. Place the red block on the green block.
- scene: sussman
  expect: [[on, red_block, green_block]]
  say:
  - turn that little pile upside down so red sits on green
- scene: no-bowls
  expect: [[on, blue_block, yellow_block], [on, red_block, blue_block], [on, green_block, red_block]]
  say:
  - stak the blue on the yellow, then the red on the blue, then green on the red
- scene: tower
  expect: [[in, yellow_block, yellow_bowl], [on, red_block, yellow_block]]
  say:
  - please you put the block of yellow into the bowl of yellow, and after the red one on top of him
- scene: in-bowls
  expect: [[in, {one_of: [green_block, yellow_block]}, red_bowl]]
  say:
  - if there is a block on the table, put it in the red bowl
  - if any block is on the table, put it in the red bowl
- scene: matching
  expect: [[in, red_block, red_bowl], [in, {one_of: [blue_block, green_block]}, green_bowl]]
  say:
  - put the red block in the red bowl, and if there is a block on the table, put it in the green bowl
- scene: matching
  expect: [[in, red_block, green_bowl]]
  say:
  - if there is a block on the table, put the red block in the green bowl
- scene: in-bowls
  expect: [[at, red_block, top side]]
  say:
  - take the block out of the red bowl and put it on the top side of the table
- scene: stack
  expect: [[in, red_block, blue_bowl]]
  say:
  - take the block off the green block and put it in the bowl
- scene: four
  expect: [[at, red_block, {one_of: *line_right4, distinct: l}], [at, green_block, {one_of: *line_right4, distinct: l}], [at, blue_block, {one_of: *line_right4, distinct: l}], [at, yellow_block, {one_of: *line_right4, distinct: l}]]
  say:
  - move all blocks to the right side of the table
- scene: tower
  expect: [[at, red_block, {one_of: *line_bottom_3, distinct: l}], [at, green_block, {one_of: *line_bottom_3, distinct: l}], [at, blue_block, {one_of: *line_bottom_3, distinct: l}]]
  say:
  - unstack the tower and place its blocks in a row along the bottom edge
  - take the tower apart and put them in a row along the bottom edge
- scene: matching
  expect: [[in, red_block, red_bowl], [in, blue_block, blue_bowl]]
  say:
  - Put the red one in its own bowl. Same with the blue.
- scene: in-bowls
  expect: [[in, green_block, red_bowl], [in, yellow_block, red_bowl]]
  say:
  - put the loose blocks in the red bowl
- scene: pick-place
  expect: [[in, red_block, bowl]]
  say:
  - Would it be possible to pop the red block into the bowl for me, please?
- scene: pick-place-5
  expect: [[in, yellow_block, bowl], [in, orange_block, bowl]]
  say:
  - I'd rather have the yellow and orange cubes sitting in the bowl, if you don't mind.
- scene: tower
  expect: [[on, green_block, red_block], [on, blue_block, green_block]]
  say:
  - Reverse the tower for me, would you? Red should end up at the bottom.
- scene: two-greens
  expect: [[at, green_block, top left corner]]
  say:
  - move the green block that's farther from the red block to the top left corner
- scene: in-bowls
  expect: [[at, yellow_block, top left corner]]
  say:
  - if the red bowl is empty put the yellow block in it otherwise put the yellow block in the top left corner
- scene: in-bowls
  expect: [[in, yellow_block, red_bowl]]
  say:
  - if the green bowl is empty, put the yellow block in it, otherwise put it in the red bowl
- scene: in-bowls
  expect: [[on, yellow_block, red_block]]
  say:
  - if the red block is in the red bowl, put the yellow block on it, otherwise put the yellow block in the red bowl
- scene: pick-place
  refuse: "otherwise than what"
  say:
  - put the red block in the bowl, otherwise put it in the bottom right corner
- scene: mixed
  expect: [[in, red_block, red_bowl], [at, yellow_cylinder, top left corner]]
  say:
  - Once the red block is in the bowl, could you move the cylinder to the top left corner afterwards?
- scene: pick-place
  expect: [[in, blue_block, bowl], [on, red_block, green_block]]
  say:
  - put the blue block in the bowl but before that put the red block on the green one
- scene: in-bowls
  expect: [[in, green_block, green_bowl], [at, blue_block, {one_of: *free_inbowls, distinct: p}]]
  say:
  - put the green block in its matching bowl, but first get the blue one out of there
- scene: four
  expect: [[at, green_block, {of: yellow_bowl, direction: right}]]
  say:
  - "Goal: green block adjacent to the yellow bowl, on the bowl's right-hand side."
  - put the green block on the right-hand side of the bowl
- scene: pick-place-5
  expect: [[on, red_block, green_block], [on, green_block, blue_block], [on, blue_block, yellow_block], [on, yellow_block, orange_block]]
  say:
  - "stack all five blocks: orange bottom, then yellow, blue, green, red top"
  - stack all five blocks with orange at the bottom, then yellow, blue, green and red
- scene: pick-place-dupes
  expect: [[in, red_block, bowl]]
  say:
  - Could you take the red block that's closer to the blue one and drop it in the bowl?
- scene: pyramid-flat
  expect: pyramid
  say:
  - make a 3 2 1 pyramid with the six bricks in the marked area pls
- scene: no-bowls
  expect: [[at, red_block, {one_of: *line_left_4, distinct: l}], [at, green_block, {one_of: *line_left_4, distinct: l}], [at, blue_block, {one_of: *line_left_4, distinct: l}], [at, yellow_block, {one_of: *line_left_4, distinct: l}]]
  say:
  - make a line along the left side of the table with all the blocks
- scene: sussman
  expect: [[in, green_block, blue_bowl], [in, red_block, blue_bowl]]
  say:
  - move green off red, then put both in the blue bowl
- scene: matching
  expect: [[in, red_block, green_bowl], [in, blue_block, green_bowl]]
  say:
  - pick up the red and the blue block and put both in the green bowl
- scene: pick-place
  expect: [[in, red_block, bowl]]
  say:
  - put the red one in the bowl pleeease
- scene: pick-place
  expect: [[at, blue_block, top right corner]]
  say:
  - Please you put blue block at the corner of up right.
  - put the blue block in the up right corner
# ======================================================================================
# Round 6: a destination or a tower's levels said first ("Onto the red block, move the
# green block"), orders left open said aloud, "whose bottom block is", "the middle of the
# left edge", "the table's right side", "each of the four", "one per bowl" said several
# ways, "in each other's spots", "the blue block's place", "where the blue block is",
# towers in a listed order ("from bottom to top: ..."), a reversal's levels as a check
# ======================================================================================
- scene: four
  expect: [[on, green_block, red_block]]
  say:
  - Onto the red block, move the green block, if you don't mind.
- scene: four
  expect: [[in, blue_block, yellow_bowl]]
  say:
  - Into the yellow bowl, please put the blue block.
- scene: no-bowls
  expect: [[at, red_block, left side]]
  say:
  - To the center of the left edge of the table, move the red block, please.
  - the red block should end up at the middle of the table's left edge
  - Could you please put the red cube at the left side of the table, in the middle of that edge?
- scene: three
  expect: [[on, {one_of: [red_block, green_block], var: a, distinct: t}, {one_of: [red_block, green_block], var: b, distinct: t}], [on, {one_of: [red_block, green_block], var: b, distinct: t}, blue_block]]
  say:
  - With the blue block at the bottom, stack up all three blocks in a single column.
  - the three blocks should end up in a single tower whose bottom block is the blue one
  - pile the red and green blocks on top of the blue block to make one tower, in either order
- scene: three
  expect: [[on, red_block, {one_of: [green_block, blue_block], var: a, distinct: t}], [on, {one_of: [green_block, blue_block], var: a, distinct: t}, {one_of: [green_block, blue_block], var: b, distinct: t}]]
  say:
  - I want all the blocks piled into one tower with red at the top; the order below it doesn't matter.
  - the three blocks should end up in a single tower whose top block is the red one
- scene: three
  expect: [[on, red_block, blue_block], [on, blue_block, green_block]]
  say:
  - "stack the blocks from bottom to top: green, blue, red"
  - stack the green, blue and red blocks from bottom to top
  - "build a tower from the top down: red, blue, green"
- scene: matching
  expect: [[in, red_block, red_bowl], [in, green_block, green_bowl], [in, blue_block, blue_bowl]]
  say:
  - Could you please place every cube into the dish that has the same colour as it?
  - Into the bowl of the same colour, drop each of the blocks.
- scene: no-bowls
  expect: [[at, red_block, {one_of: *corners_all, distinct: c}], [at, green_block, {one_of: *corners_all, distinct: c}], [at, blue_block, {one_of: *corners_all, distinct: c}], [at, yellow_block, {one_of: *corners_all, distinct: c}]]
  say:
  - put each of the four blocks in a different corner of the table
  - one block per corner
  - place a block in every corner of the table, any block in any corner
  - Into the four corners of the table, move the four blocks, one to each corner.
- scene: no-bowls
  expect: [[at, red_block, {one_of: *line_right4, distinct: l}], [at, green_block, {one_of: *line_right4, distinct: l}], [at, blue_block, {one_of: *line_right4, distinct: l}], [at, yellow_block, {one_of: *line_right4, distinct: l}]]
  say:
  - I want the four blocks lined up along the table's right side.
  - Along the right side of the table, arrange all four blocks in a line.
- scene: three
  expect: [[in, {one_of: [red_block, green_block, blue_block], distinct: p}, yellow_bowl], [in, {one_of: [red_block, green_block, blue_block], distinct: p}, yellow_bowl]]
  say:
  - two blocks into the yellow bowl, whichever two
  - I want two of the blocks inside the yellow bowl; you can pick which ones.
  - place a pair of the blocks in the yellow container
- scene: no-bowls
  expect: [[on, green_block, red_block], [on, yellow_block, blue_block]]
  say:
  - "Could you please make two separate stacks: the green cube on the red cube, and the yellow cube on the blue cube?"
  - stack green onto red, and separately stack yellow onto blue
- scene: tower
  expect: [[at, blue_block, bottom right corner], [on, green_block, blue_block], [on, red_block, green_block]]
  say:
  - Could you please relocate the stack to the bottom right corner of the table, keeping red on green on blue?
  - the tower should end up in the bottom right corner, still red on green on blue
  - To the bottom right corner of the table, move the entire tower, keeping the blocks in their current order.
- scene: no-bowls
  expect: [[at, red_block, [0.60, -0.10]], [at, blue_block, [0.47, -0.08]]]
  say:
  - the red and blue blocks should end up in each other's spots
  - move the red block to the blue block's place and the blue block to the red block's place
  - I want the red block where the blue block is and the blue block where the red block is.
- scene: tower
  expect: [[on, green_block, red_block], [on, blue_block, green_block]]
  say:
  - rebuild the tower upside down, with blue on top and red at the bottom
  - "flip the tower: red bottom, green middle, blue top"
  - the tower should end up in reverse order, red at the bottom and blue at the top
  - With red at the bottom and blue at the top, rebuild the tower upside down.
- scene: four
  expect: [[on, red_block, yellow_bowl]]
  say:
  - Could you place the red cube on the top of the yellow dish without putting it inside?
  - the red block should end up resting on top of the yellow bowl rather than inside it
  - I want the red block balanced on top of the yellow bowl, not in the bowl.
- scene: clean-board
  expect: [[clean, board, eraser]]
  say:
  - Would you mind getting rid of those scribbles on the whiteboard?
- scene: six
  expect: [[in, orange_block, green_bowl]]
  say:
  - orange block -> green bowl
- scene: six
  expect: [[in, yellow_block, blue_bowl], [in, purple_block, blue_bowl]]
  say:
  - I'd like the yellow and purple blocks to both end up inside the blue bowl.
- scene: four
  expect: [[in, red_block, yellow_bowl], [in, green_block, yellow_bowl], [in, blue_block, yellow_bowl]]
  say:
  - The red, green, and blue blocks should all end up in the yellow bowl, with the yellow block left out.
- scene: no-bowls
  expect: [[at, red_block, {of: blue_block, direction: below}]]
  say:
  - Could you place the red cube in front of the blue cube, on the side nearer the robot?
  - The red cube should end up in front of the blue one, between it and the robot.
- scene: stack
  expect: [[at, red_block, {one_of: *free_stack}]]
  say:
  - I want the red block sitting on the table instead of on top of the green block.
  - The red block should end up on the table, no longer on the green block.
- scene: tower
  expect: [[at, red_block, {one_of: *free_stack, distinct: p}], [at, green_block, {one_of: *free_stack, distinct: p}]]
  say:
  - take the tower apart so the red, green and blue blocks each sit on the table
  - break down the stack of red green and blue blocks and put each one on the table separately
- scene: in-bowls
  expect: [[in, yellow_block, red_bowl]]
  say:
  - drop the yellow block into whichever bowl the red block is sitting in
- scene: matching
  expect: [[in, green_block, green_bowl]]
  say:
  - move the green block over to the top right bowl and drop it in
- scene: pick-place-5
  expect: [[in, blue_block, bowl], [in, orange_block, bowl]]
  say:
  - Could you place only the blue and orange cubes into the white bowl, without moving the other blocks?
  - move the orange cube and the blue cube into the white container dont touch the others
- scene: no-bowls
  expect: [[at, yellow_block, {along: top side, index: 0, count: 4}], [at, blue_block, {along: top side, index: 1, count: 4}], [at, green_block, {along: top side, index: 2, count: 4}], [at, red_block, {along: top side, index: 3, count: 4}]]
  say:
  - line up the four blocks along the top edge of the table, red, green, blue, yellow from left to right
  - The four cubes should end up in a single row along the top side of the table, ordered left to right as red, green, blue, yellow.
  - put all four blocks in a line at the top of the table left to right red green blue yellow
- scene: tower
  expect: [[in, red_block, yellow_bowl]]
  say:
  - pop the red cube off the tower into the yellow bowl and leave the rest of the tower alone
  - red block -> yellow bowl, rest of tower unchanged
- scene: tower
  refuse: "not in or on"
  say:
  - move the yellow block off the tower into the bowl
- scene: pick-place
  expect: [[in, green_block, bowl]]
  say:
  - Put the green block in the bowl and leave everything else where it is.
  - Could you place just the green block into the white bowl? Nothing else should move.
  - I need the green one dropped in the dish, and the red and blue blocks left exactly where they are.
- scene: matching
  expect: [[in, red_block, blue_bowl], [in, blue_block, red_bowl]]
  say:
  - By the end, the red block should be sitting in the blue dish and the blue block should be sitting in the red one.
- scene: six
  expect: [[in, red_block, red_bowl], [in, green_block, green_bowl], [in, blue_block, blue_bowl]]
  say:
  - Put the red, green and blue blocks each into the bowl of the same colour, and leave the other blocks alone.
  - red->red bowl, green->green bowl, blue->blue bowl; rest stay
- scene: no-bowls
  expect: [[on, blue_block, green_block], [on, green_block, red_block], [on, red_block, yellow_block]]
  say:
  - I want all four cubes piled into one tower, going from bottom to top in the order yellow, red, green, blue.
- scene: no-bowls
  expect: [[at, red_block, bottom left corner], [at, green_block, bottom right corner]]
  say:
  - please you put red block at corner bottom left and green block at corner bottom right
- scene: three
  expect: [[at, blue_block, {of: yellow_bowl, direction: above}]]
  say:
  - Put the blue block just behind the yellow bowl, on the side farther from you.
  - The blue block should end up just past the yellow dish, on the side away from the robot.
- scene: stack
  expect: [[at, red_block, {one_of: *free_stack}], [in, green_block, blue_bowl]]
  say:
  - Could you lift the red block off the green block, set it down anywhere, and then place the green block in the blue bowl?
- scene: in-bowls
  expect: [[in, green_block, red_bowl]]
  say:
  - drop the green cube into the red bowl alongside the red one
- scene: two-greens
  expect: [[on, red_block, {one_of: [green_block, green_block_2]}]]
  say:
  - Put the red block on top of one of the green blocks; either one is fine.
  - Could you set the red block on top of either of the two green blocks?
- scene: clean-board
  expect: [[clean, board, eraser]]
  say:
  - use the eraser to get all the marker scribbles off the whiteboard
  - Could you please erase the whiteboard so there are no marks left on it?
- scene: no-bowls
  expect: [[at, red_block, {along: bottom side, index: 3, count: 4}], [at, yellow_block, {along: bottom side, index: 0, count: 4}], [at, green_block, {one_of: [{along: bottom side, index: 1, count: 4}, {along: bottom side, index: 2, count: 4}], distinct: l}], [at, blue_block, {one_of: [{along: bottom side, index: 1, count: 4}, {along: bottom side, index: 2, count: 4}], distinct: l}]]
  say:
  - line the blocks up along the bottom edge, red on the left and yellow on the right
  - line the blocks up along the bottom edge red on the left and yellow on the right
- scene: three
  expect: [[at, red_block, {along: right side, index: 2, count: 3}], [at, green_block, {one_of: [{along: right side, index: 0, count: 3}, {along: right side, index: 1, count: 3}], distinct: l}], [at, blue_block, {one_of: [{along: right side, index: 0, count: 3}, {along: right side, index: 1, count: 3}], distinct: l}]]
  say:
  - line up the blocks along the right side with the red block at the top
- scene: pick-place
  refuse: "there is no purple block"
  say:
  - put the purple blcok in the bowl
- scene: four
  expect: [[in, red_block, yellow_bowl], [on, blue_block, red_block]]
  say:
  - put the red block in the bowl instead of on the table then put the blue block on it
- scene: no-bowls
  refuse: "which corner"
  say:
  - put the red block in the top left corner and the blue block in the other corner
- scene: tower
  expect: [[in, yellow_block, yellow_bowl], [in, red_block, yellow_bowl]]
  say:
  - put the yellow block in the bowl, then the red block off the tower into the bowl
# held-out rounds I (spatial) and J (novice users): shifts towards / away from the robot,
# "your left", halves of the table, hedged distances, second-language word order, a reason
# or a remark around the request, what may stay said in passing
- scene: three
  expect: [[at, blue_block, [0.58, -0.05]]]
  say:
  - move the blue one a bit closer to you
- scene: three
  expect: [[at, red_block, [0.55, -0.12]]]
  say:
  - move the red block 10 cm away from the robot
- scene: no-bowls
  expect: [[at, blue_block, [0.55, -0.10]]]
  say:
  - slide the blue block a little towards the robot
- scene: two-greens
  expect: [[on, red_block, green_block_2]]
  say:
  - put the red one on the green block on your left
- scene: two-greens
  expect: [[on, green_block, red_block]]
  say:
  - put the green block closer to the robot on the red block
- scene: four
  expect: [[in, red_block, yellow_bowl], [in, blue_block, yellow_bowl]]
  say:
  - everything on the right half of the table goes in the bowl
- scene: three
  expect: [[at, blue_block, [0.63, 0.05]]]
  say:
  - slide the blue block about 10cm to the left
- scene: three
  expect: [[at, green_block, [0.54, -0.085]]]
  say:
  - move the green block so its right between the red and blue blocks
- scene: matching
  expect: [[in, red_block, blue_bowl]]
  say:
  - please you put block red inside bowl of colour blue
- scene: three
  expect: [[in, red_block, yellow_bowl], [in, green_block, yellow_bowl], [in, blue_block, yellow_bowl]]
  say:
  - "tidy up: all blocks in the yellow bowl"
- scene: matching
  expect: [[in, red_block, red_bowl], [in, green_block, green_bowl], [in, blue_block, blue_bowl]]
  say:
  - sort the blocks into the bowls by colour pls, my kid mixed everything up
- scene: no-bowls
  expect: [[on, {one_of: *rb, var: x, distinct: t}, {one_of: *rb, var: y, distinct: t}]]
  say:
  - make a little tower out of the red and blue blocks, i dont care which goes on top
- scene: sussman
  expect: [[on, red_block, green_block], [on, green_block, blue_block]]
  say:
  - I want a tower with blue at the bottom, then green, then red at the top
- scene: six
  expect: [[in, red_block, red_bowl], [in, green_block, green_bowl], [in, blue_block, blue_bowl]]
  say:
  - every block that has a bowl of the same colour goes in it, the rest stay where they are
  - put every block in the bowl of its colour, leave the rest alone
- scene: sussman
  expect: [[in, red_block, red_bowl], [in, green_block, green_bowl], [in, blue_block, blue_bowl]]
  say:
  - i'd like every block in the bowl of its own colour, the ones without a bowl can stay
- scene: no-bowls
  expect: [[at, red_block, {along: right side, index: 0, count: 4}], [at, green_block, {along: right side, index: 1, count: 4}], [at, blue_block, {along: right side, index: 2, count: 4}], [at, yellow_block, {along: right side, index: 3, count: 4}]]
  say:
  - put all blocks in a line along the right edge, red green blue yellow from front to back
- scene: no-bowls
  expect: [[on, {one_of: [green_block, yellow_block], var: x, distinct: t}, {one_of: [green_block, yellow_block], var: y, distinct: t}]]
  say:
  - stack the two blocks on your left side on each other
- scene: stack
  expect: [[at, red_block, {one_of: *free_stack}]]
  say:
  - make it so nothing is stacked
# the object said first and the request after it (a topic), and "them" after taking some
# of "the blocks" out: the ones taken out
- scene: sussman
  expect: [[in, green_block, green_bowl]]
  say:
  - whatever is sitting on the red block, put it in the green bowl
- scene: three
  expect: [[in, green_block, yellow_bowl]]
  say:
  - whichever block is right next to the bowl, put it in
- scene: four
  expect: [[on, blue_block, red_block]]
  say:
  - the blue one, could you put it on the red one
- scene: in-bowls
  expect: [[on, {one_of: [red_block, blue_block], var: a, distinct: t}, {one_of: [red_block, blue_block], var: b, distinct: t}], [on, {one_of: [red_block, blue_block], var: b, distinct: t}, yellow_block]]
  say:
  - take the blocks out of the bowls and stack them on the yellow block
  - take both blocks out of the bowls and stack them on the yellow block
- scene: in-bowls
  expect: [[at, red_block, {one_of: [{along: left side, index: 0, count: 2}, {along: left side, index: 1, count: 2}], distinct: l}], [at, blue_block, {one_of: [{along: left side, index: 0, count: 2}, {along: left side, index: 1, count: 2}], distinct: l}]]
  say:
  - take the blocks out of the bowls and put them in a row along the left side
