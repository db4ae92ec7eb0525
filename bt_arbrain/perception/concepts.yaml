# Perception concept models: the one place for colour models and geometric priors.
#
# Colours are OpenCV HSV (H 0..179, S and V 0..255); a range is [h_lo, s_lo, v_lo, h_hi,
# s_hi, v_hi] and a colour may list several ranges (red wraps around H = 0). Lighting
# lightens rendered and real colours, so tune these on captured images, not on the
# objects' nominal RGB. Heights are metres above the table plane (base z = 0).
#
# kind: box    rigid box, its dimensions from bt_arbrain.catalog (model); touching
#              instances are separated; pose, extent and state are inferred.
#       bowl   open bowl (catalog.BOWL): centre and rim from a circle fit.
#       board  whiteboard (catalog.BOARD): plane, pose and the residual ink grid.
#       ink    marks on the board (used by the board, never an object of its own).
#       area   flat marked region on the table (catalog.PYRAMID.area_size).
# id: the object id; "{color}" is the colour name, "{k}" a running index (contracts.md).
# symmetry: n-fold yaw symmetry of the top face (2 for a brick, 4 for a cube).

plane:
  inlier_band: 0.006      # |z| (m) of points used to fit the table plane
  max_tilt_deg: 3.0       # fitted plane vs base xy plane; beyond it calibration is wrong
  max_offset: 0.012       # fitted plane height at the points' centre (m)
  min_inliers: 400        # table pixels needed to fit and verify the plane

segmentation:
  min_pixels: 30          # smaller colour blobs are noise
  layer_step: 0.006       # neighbouring top-down cells further apart (m) are different objects
  min_face_fraction: 0.3  # an instance smaller than this part of its expected face is dropped

concepts:
  block:
    kind: box
    model: BLOCK
    id: "{color}_block"
    symmetry: 4
    height: [0.02, 0.3]        # a block's top is at least half a block up
    colors:
      red: [[0, 150, 60, 6, 255, 255], [172, 150, 60, 179, 255, 255]]
      green: [[45, 150, 50, 80, 255, 255]]
      blue: [[105, 170, 60, 125, 255, 255]]
      yellow: [[22, 150, 80, 34, 255, 255]]
      orange: [[9, 205, 80, 20, 255, 255]]
      purple: [[135, 120, 50, 160, 255, 255]]
      cyan: [[85, 150, 60, 100, 255, 255]]
  brick:
    kind: box
    model: BRICK
    id: "brick_{k}"
    symmetry: 2
    height: [0.015, 0.3]       # the lowest brick top (flat) is at 3 cm
    colors:
      tan: [[9, 100, 60, 21, 200, 255]]
  eraser:
    kind: box
    model: ERASER
    id: "eraser"
    symmetry: 2
    height: [0.015, 0.25]
    colors:
      dark: [[0, 0, 0, 179, 255, 60]]
  bowl:
    kind: bowl
    id: "bowl"
    height: [0.015, 0.07]       # the wall and rim; from above the floor looks like the table
    colors:
      white: [[0, 0, 120, 179, 40, 255]]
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
      light_blue: [[95, 40, 150, 112, 140, 255]]
