# Perception concept models: the one place for colour models and geometric priors.
#
# Colours are OpenCV HSV (H 0..179, S and V 0..255); a range is [h_lo, s_lo, v_lo, h_hi,
# s_hi, v_hi] and a colour may list several ranges (red wraps around H = 0). Lighting
# lightens rendered and real colours, so tune these on captured images, not on the
# objects' nominal RGB. Heights are metres above the table plane (base z = 0).
#
# palette: colours shared by several concepts (the blocks and the bowls come in the same
#          ten colours); a concept lists palette names, or gives its own ranges by name.
# kind: box    rigid box, its dimensions from bt_arbrain.catalog (model); touching
#              instances are separated; pose, extent and state are inferred.
#       bowl   open bowl (catalog.BOWL): found by its floor, centre and rim from a ring
#              fit; its pixels are claimed before the boxes' (a block of its colour).
#       board  whiteboard (catalog.BOARD): plane, pose and the residual ink grid.
#       ink    marks on the board (used by the board, never an object of its own).
#       area   flat marked region on the table (catalog.PYRAMID.area_size).
#       round  a cylinder standing or a sphere: not segmented on its own, but found among
#              a box concept's segments whose top is a disc (pipeline.round_detection).
# id: the object id; "{color}" is the colour name, "{k}" a running index (contracts.md);
#     ids: per-colour exceptions to it (the pick-place scene's white bowl is "bowl").
# symmetry: n-fold yaw symmetry of the top face (2 for a brick, 4 for a cube).
# stack: how many boxes of its own kind a box may hide completely beneath it (a tower
#        of four blocks seen from above shows one top face).

plane:
  inlier_band: 0.006      # |z| (m) of points used to fit the table plane
  max_tilt_deg: 3.0       # fitted plane vs base xy plane; beyond it calibration is wrong
  max_offset: 0.012       # fitted plane height at the points' centre (m)
  min_inliers: 400        # table pixels needed to fit and verify the plane

# The table's median colour (RGB) under the light the colour ranges below were tuned in
# (tiny renderer, light from (0.4, 0.3, 1), white); frames are scaled per channel to bring
# the table back to it (perception/white_balance.py). Re-measure for a new set-up.
white_balance:
  table_rgb: [121, 121, 125]
  max_gain: 2.0

segmentation:
  min_pixels: 30          # smaller colour blobs are noise
  layer_step: 0.006       # neighbouring top-down cells further apart (m) are different objects
  min_face_fraction: 0.3  # an instance smaller than this part of its expected face is dropped

# Measured on the tiny renderer (light from (0.4, 0.3, 1)): a top face renders at about
# 0.95 of its nominal value V, side faces at 0.6-0.8, with S and H unchanged. The ranges
# hold top and side faces, keep >= 10 units (2.5 sigma of the perception-noise fault's
# colour noise) from each other, from the table (H any, S 8, V 125) and from the eraser.
# Rendered (H, S, V top / side min): red (0, 226, 205/129), orange (14, 243, 243/153),
# brown (12, 207, 101/64), tan bricks (15, 157, 174/109), yellow (26, 229, 230/145),
# green (63, 220, 169/106), cyan (92, 226, 205/129), blue (114, 228, 218/137),
# purple (140, 205, 182/114), pink (166, 139, 237/149), gray (-, 16, 97/61),
# white (-, 0, 232/146), eraser (-, 39, 33/21), light-blue area (103, 81, 230/145).
palette:
  red: [[0, 170, 70, 5, 255, 255], [172, 170, 70, 179, 255, 255]]
  orange: [[9, 215, 128, 19, 255, 255]]        # brighter and more saturated than brown
  brown: [[6, 180, 38, 19, 235, 127]]          # darker than orange, more saturated than tan
  yellow: [[21, 150, 80, 34, 255, 255]]
  green: [[45, 150, 50, 80, 255, 255]]
  cyan: [[85, 150, 60, 100, 255, 255]]
  blue: [[105, 170, 60, 125, 255, 255]]        # the light-blue area is far less saturated
  purple: [[128, 140, 50, 154, 255, 255]]
  # Between purple and red in hue, half their saturation. From H 155: a bluish light shifts
  # pink down to 157-158, which fell between the two (tabletop seed 21, combined fault).
  pink: [[155, 90, 90, 171, 200, 255]]
  gray: [[0, 0, 48, 179, 50, 115]]             # darker than the table, brighter than the eraser
  white: [[0, 0, 136, 179, 40, 255]]           # brighter than the table

concepts:
  block:
    kind: box
    model: BLOCK
    id: "{color}_block"
    symmetry: 4
    stack: 3
    height: [0.02, 0.3]        # a block's top is at least half a block up
    colors: [red, orange, brown, yellow, green, cyan, blue, purple, pink, gray]
  brick:
    kind: box
    model: BRICK
    id: "brick_{k}"
    symmetry: 2
    stack: 2
    height: [0.015, 0.3]       # the lowest brick top (flat) is at 3 cm
    colors:
      tan: [[9, 115, 80, 21, 179, 255]]         # less saturated than brown and orange
  eraser:
    kind: box
    model: ERASER
    id: "eraser"
    symmetry: 2
    height: [0.015, 0.25]
    colors:
      dark: [[0, 0, 0, 179, 255, 45]]
  cylinder:
    kind: round
    id: "{color}_cylinder"
    height: [0.02, 0.3]
    colors: [red, orange, brown, yellow, green, cyan, blue, purple, pink, gray]
  sphere:
    kind: round
    id: "{color}_sphere"
    height: [0.02, 0.3]
    colors: [red, orange, brown, yellow, green, cyan, blue, purple, pink, gray]
  bowl:
    kind: bowl
    id: "{color}_bowl"
    ids: {white: "bowl"}
    height: [0.003, 0.07]       # the floor (6 mm up), the wall and the rim
    colors: [white, red, orange, brown, yellow, green, cyan, blue, purple, pink, gray]
  board:
    kind: board
    id: "board"
    height: [0.004, 0.02]
    colors:
      white: [[0, 0, 200, 179, 40, 255]]
  ink:
    kind: ink
    id: "ink"
    height: [0.004, 0.02]
    colors:
      blue_black: [[100, 90, 30, 135, 255, 230]]
  pyramid_area:
    kind: area
    id: "pyramid_area"
    height: [-0.01, 0.006]
    colors:
      # H from 85: in a bright light the rendered area clips to (204, 255, 255), hue 90 (a
      # camera overexposes the same way); cyan blocks stay apart by saturation (>= 150).
      light_blue: [[85, 40, 150, 112, 140, 255]]
