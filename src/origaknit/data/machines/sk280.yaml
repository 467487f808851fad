# A Silver Reed 24-stitch punchcard machine (SK280 class) with the AG24 intarsia carriage and
# no ribber: tuck rows are selected by a punched card; purls are re-formed with a latch tool.
# Values marked `verified: false` are flagged in the instructions.
name: Silver Reed SK280 punchcard machine + AG24 intarsia carriage (no ribber)
needles: 200                 # L100..L1, R1..R100, no needle 0            [sure]
needle_pitch_mm: 4.5         # standard gauge                               [sure]
start_side: right            # row 1 starts with the carriage on the right (COR), as Japanese
                             # manuals do                                   [sure]
# Needle selection for tuck rows: a 24-stitch punchcard.
patterning: punchcard
punchcard: punchcard24
selection_image:
  selected_means: knit       # a selected (black) needle knits with cam T, others tuck [verify]
  first_pass: bottom         # the image's bottom row is the first pass              [verify]
  knit_side: true            # columns as seen from the knit side: pixel 0 = chart
                             # stitch 1, the knitter's rightmost needle              [verify]
  verified: false
ribber: null                 # no ribber: purls are re-formed with a latch tool
carriages:
  main:
    name: main carriage
    tuck_cam: true           # cam dial T                                   [sure]
    knits_ribber: false      # no ribber
  intarsia:
    name: AG24 intarsia carriage
    tuck_cam: false          # no tuck cam                                  [verify]
    knits_ribber: false      # does not knit ribber needles                 [verify]
    verified: false
limits:
  tuck_loops_per_needle: 3   # loops a needle holds at most (one tool caps at 3)   [sure]
  min_block_stitches: 1      # an intarsia block may be one stitch (a vertical crease)
  max_balls_per_row: 12      # practical limit on separate yarns laid in one row  [verify]
  max_carry_stitches: 6      # a ball's yarn is carried (floated) at most this far  [verify]
methods:
  # How each stitch is worked, per carriage. `when`: before (between the previous row and
  # this one) or after (once the row is knitted).
  purl_ribber:
    text: >-
      transfer the stitch to the opposite ribber needle before its first purl row, knit the
      purl run on the ribber, and transfer it back to the main bed after its last purl row
    verified: true
  purl_reform:
    text: >-
      drop the stitch down its column and latch it back up as a knit stitch on the side facing
      you (the purl side), so it shows as purl on the front
    verified: true
  tuck_cam:
    text: >-
      cam T with needle selection: the tucking needles hold the yarn without knitting in the
      tuck row; the next row (cam back to 0) knits both loops off
    verified: false          # electronic selection polarity on the SK840          [verify]
  tuck_hand:
    text: >-
      before the row, pull each tucking needle out to holding position (D) so the pass leaves
      it alone; after the row, lift the yarn lying in front of it into its hook with a
      transfer tool (it now holds its old loop and the new yarn) and push it back to B; the
      next row knits both loops off
    verified: false          # the hand method on the intarsia carriage           [verify]
  twist:
    text: >-
      before the row: lift both loops onto two transfer tools, put back first the loop that
      must show on top on the knit side, then the other, so the two stitches cross
    verified: true
  cast_on:
    text: e-wrap (or waste-yarn) cast-on with the main yarn over the needles in work
    verified: true
  bind_off:
    text: latch-tool bind-off over the needles in work
    verified: true
  increase:
    text: bring the new edge needle(s) to working position (B) before the row; e-wrap them
    verified: true
  decrease:
    text: move the edge stitch(es) inwards with a transfer tool and put the emptied needles out of work (A)
    verified: true
yarns:
  main:
    name: main yarn (acrylic microfibre, as in the paper)
    metres_per_stitch: 0.012   # at 3 st/cm jersey; measure yours          [verify]
  fusible:
    name: heat-fusible yarn (Grilon K85, 390 denier), held together with the main yarn
    metres_per_stitch: 0.012
    heat_set: {temperature_c: 85, time_s: 60, verified: false}  # named for its melting point
