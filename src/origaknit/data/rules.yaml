# origaknit's stitch rules, after the paper's Methods section.
# Copy this file, change what you need and pass it with --rules FILE: keys you leave out keep
# these defaults; unknown keys are errors.

orientation:
  # A crease within this many degrees of horizontal (a course) or vertical (a wale) is
  # straight; any other is diagonal: "/" rises to the right, "\" falls to the right, both as
  # seen from the front (knit side) with y up. Measured in mm, before the stitch grid.
  straight_tolerance_deg: 22.5

# Stitch per orientation and fold. Straight creases take purl, tuck or none; diagonals take
# left_twist, right_twist or none.
stitches:
  horizontal: {M: purl, V: tuck}     # a row of purl folds mountain; a row of tuck, valley
  vertical: {M: tuck, V: purl}       # a column of tuck folds mountain; of purl, valley
  slash: {M: right_twist, V: left_twist}       # "/"
  backslash: {M: left_twist, V: right_twist}   # "\"

tuck:
  # Which needles tuck along a horizontal valley: "all" (the paper's row of tuck) or
  # "alternate" (stitches 1, 3, 5 ... counted from the left; the others knit).
  needles: all

twist:
  # Rows between twist pairs along a diagonal: 1 twists every row; "auto" twists every row
  # only where the line moves 2 or more stitches per row, else every second row, so that no
  # loop is twisted in two consecutive rows (the paper: that overstretches the yarn).
  row_step: auto

intersections:
  # Fixed by the paper, listed here so the chart's behaviour is stated in one place:
  # diagonal x diagonal -> knit; horizontal x vertical -> the common stitch, or purl where they
  # differ (a tuck unit touched by purl becomes purl in both its cells); diagonal x straight
  # -> the straight crease's stitch, and twist pairs touching it are left knit.
  diagonal_x_straight: straight

fusible:
  # Heat-fusible yarn is held with the main yarn in every panel knit stitch that has no crease
  # cell within this many rows along its wale (0 = only the crease cells themselves stay soft).
  wale_clearance: 1
