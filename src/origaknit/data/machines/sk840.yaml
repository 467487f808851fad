# Silver Reed SK840 with the SRP60N ribber and the AG24 intarsia carriage: the paper's set-up.
#
# Every value marked `verified: false` or [verify] is flagged in the instructions ("swatch
# first"): check it on your machine and set it to true in your own copy (--machine FILE.yaml,
# which may start with `extends: sk840` and change only what differs). [sure] means a source
# states it for this machine or part; `source:` names it. Sources (short names used below):
#   paper       the origaknit paper's Methods (all samples knitted on SK840 + SRP60N + AG24)
#   machineagency  github machineagency/howto, silver_reed/README.md (an SK840 lab guide)
#   cci         wiki.cci.arts.ac.uk, the SK840 pages (Basic skills, Intarsia)
#   needlesofsteel  needlesofsteel.blogspot.com (2007/02, 2007/05, 2011/08: EC1 set-up)
#   ctrlknit    github Helguli/CtrlKnit, README.md and src/pattern.cpp
#   srfirmware  github MathKnitting/silverreed-firmware, lib/silverreed/src/pattern.cpp
#   ayab        github AllYarnsAreBeautiful/ayab-desktop (engine.py), ayab-manual, and
#               ayab-hardware issue 75 ("not yet available, we are still working on it")
#   silverduino  github romkal/silverduino, issue 1 (its author: "It was never really finished")
#   alessandrina  alessandrina.com (ribber racking, Studio selection in the same row)
#   ojolly      fastlane.ojolly.net/2012/09/the-good-tuck.html, ojolly.net 2023 "A good tuck 2"
#   mkm         machineknittingmonthly.net/helpline/float-on (a float laid into the hook)
#   brighton    blogs.brighton.ac.uk/knitting (needle positions, emptied needles)
name: Silver Reed SK840 + SRP60N ribber + AG24 intarsia carriage
needles: 200                 # L100..L1, R1..R100, no needle 0                      [sure]
needle_pitch_mm: 4.5         # standard gauge                                         [sure]
start_side: right            # row 1 starts with the carriage on the right (COR), as Japanese
                             # manuals do                                             [sure]
# Needle selection for tuck rows is electronic: the carriage selects in the same pass it
# knits (alessandrina: "Studio machines are able ... to select and knit in the same row").
# The SK840 has no punchcard reader: every source names only the EC1, PE1, DesignaKnit and
# open controllers (srfirmware's comparison lists SilverKnit + DAK, PC-10, EC-1). [verify]
patterning: electronic
punchcard_reader: false
mylar: ec1
selection_image:
  # needles.png: black = selected. With the Cam Lever on tuck a selected needle knits and an unselected one
  # tucks, as on Silver Reed punchcards where a hole knits and a blank tucks (knitwords 2023,
  # needlesofsteel 2007/02: without the EC1's reverse switch the unmarked squares tucked).
  selected_means: knit       #                                                        [verify]
  first_pass: bottom         # the image's bottom row is knitted first: Ctrl+Knit
                             # (pattern.cpp) and AYAB desktop (engine.py) both do  [sure]
  knit_side: false           # columns as the knitter sees the bed: pixel 0 is the knitter's
                             # leftmost needle, as Ctrl+Knit and AYAB desktop read it   [sure]
  # The pass that selects a row's needles: 0, that row's own pass (the SK840's electronic
  # patterning selects as the carriage knits, so a selection row is read by the pass that
  # knits it: manual p. 34); 1, the pass before it (a carriage that selects the next row's
  # needles as it knits this one, as Brother's electronic machines do: a profile for one sets
  # 1, and the set-up's last free pass then selects the first row)                     [verify]
  lead: 0
  verified: false
routes:
  # How each selection output reaches the needles (the routes not available are under
  # unavailable_routes below).
  - name: Ctrl+Knit
    output: needles
    text: >-
      copy the PNG to the SD card and choose it after the free passes, stepping it to the
      selection row the plan gives at each set-up; Ctrl+Knit counts needles from the
      Needle-1 Cam (column 0 is the needle right of it), knits the bottom
      image row first and does not mirror; it takes the colour of the top-left pixel as "not
      selected" (its invert option works the opposite way to the EC1's)
    source: >-
      ctrlknit
    verified: true
    top_left_unselected: true   # the same source                                        [sure]
  - name: EC1 mylar sheet
    output: ec1
    text: >-
      mark the squares shown on the sheet with the sheet pen, insert it in the EC1 and set
      the pattern width the sheet's note gives; marked squares select (they knit with the
      Cam Lever on tuck), so leave the reverse switch off; at each selection set-up turn the
      sheet to the row the plan gives, keep the Inspection Switch on through the free passes
      and switch it off after them, so the EC1 memorises that row; which needle the sheet's
      column 1 falls on depends on the Needle-1 Cam: check it on the first tuck row
    source: >-
      needlesofsteel
    verified: false
  - name: PE1 or DesignaKnit
    output: needles
    text: >-
      enter the selection image as a two-colour pattern (black selected) in the PE1 or in
      DesignaKnit and download it to the machine as their manuals describe
    source: >-
      srfirmware (lists them), knitwords (DAK with a Silverlink cable)
    verified: false
# What the plan's header warns of before the first row, each with where it comes from.
known_risks:
  weights:
    text: >-
      rows with yarns laid by hand pull unevenly: hang the claw weights close under the
      needles across the whole width and move them up every 10 to 15 rows, more of them
      under long runs of such rows and under the tuck rows
    source: >-
      SK840 Knitting Manual (claw weights moved up as the work grows); lacecarriage.com
      (tucked work "tends to rise up")
    verified: false
  balls:
    text: >-
      number every ball on a tag before you start and keep the balls on the floor in front
      of the machine in the order of their blocks, left to right as you face the bed; wind
      balls of a metre or less on bobbins; after each row, turn back any ball the row has
      twisted round its neighbour, so the strands do not tangle
    source: >-
      our method (no source for this machine)
    verified: false
  tails:
    text: >-
      weave every tail in along its own stitches: tails with fusible yarn (main + fusible
      balls, fusible strands) into panel stitches only (a fusible strand in a crease stiffens
      it when heat-set), tails of main yarn into the crease or the stitches beside it
    source: >-
      the paper (creases acrylic only)
    verified: true
  ribber:
    text: >-
      the ribber stays lowered except for the rows that say to raise it
    verified: true
unavailable_routes:
  # Routes a knitter may look for that do not exist for this machine: the instructions say so
  # in one line each, and offer them nowhere.
  - name: AYAB
    text: >-
      AYAB does not drive Silver Reed machines yet (its interface for them is "not yet
      available"; the silverduino board was "never really finished"), so it is not offered
    source: >-
      ayab-hardware issue 75, silverduino issue 1
    verified: true
ribber: SRP60N               # null for a machine without a ribber
ribber_settings: >-
  set the ribber carriage to knit in both directions, with only the ribber needles that hold
  a purl stitch in working position (B) and all others out of work (A); ribber's Stitch Dial
  at the main carriage's setting
# The machine's own names for its controls and tools, as the SK840 Knitting Manual prints
# them (Cam Lever, Stitch Dial, Russel Levers, Tappet Tool: pp. 8-24), and the Cam Lever's
# setting per kind of row. The manual's lever markings (0, S, T) are not legible in the
# scan: the words are used, not the symbols.                                       [sure]
words:
  cam_lever: Cam Lever
  stitch_dial: Stitch Dial
  russel_levers: Russel Levers
  tappet_tool: Tappet Tool
  # the Row Counter as knitters write its reading (RC000); the manual names the part "Row
  # Counter" (p. 34) and prints no short form                                         [verify]
  row_counter: RC
  cam_settings: {knit: stockinet, tuck: tuck, slip: slip}
# How the fusible yarn may go in, for --yarns auto (the paper's intarsia; plated on the
# AG24; laid in at D on the main carriage: no source describes this use)           [verify]
yarn_methods: [intarsia, plated, laid-in]
# Needle positions, back to front: A out of work, B working, C upper working, D holding
# (the manual uses these four: pp. 7-19)                                             [sure]
needle_positions: [A, B, C, D]
# The two end needles of a row that tucks knit instead (they are selected): an end needle's
# tuck lifts off easily (needlesofsteel 2007/05)                                     [verify]
end_needles: knit
carriages:
  main:
    name: main carriage
    tuck_cam: true           # the Cam Lever's tuck setting                              [sure]
    knits_ribber: true       # with the ribber carriage coupled                        [sure]
    catches_empty_needles: true  # a needle pushed from A to B is knitted in by the pass
                                 # (manual p. 7, increasing 1 stitch)                   [sure]
    # What one pass does to a needle, by setting: the first rule that matches a needle's
    # position, where its loop sits (hook or latch: behind the open latch) and whether it
    # is selected gives what it does (knit, tuck, slip: the loop stays, no yarn taken) and
    # where the needle and its new loop end. Unlisted fields match anything.
    passes:
      knit:                  # Russel Levers at II: needles in C and D knit back to B (p. 19)
        - {position: [B, C, D], action: knit, after: B, loop_after: hook}
      tuck:
        # needles in upper working position (C) or held (D, Russel Levers at II) knit
        # whatever the selection: manual p. 10 ("Needles in C position will knit and return
        # to B position") and p. 19, which says so for stockinet and sends held needles
        # back to B for pattern knitting; that a D needle knits on a tuck row is our
        # reading: swatch it                                                  [verify]
        - {position: [C, D], action: knit, after: B, loop_after: hook}
        - {position: B, selected: true, action: knit, after: B, loop_after: hook}
        - {position: B, selected: false, loop: hook, action: tuck, after: B, loop_after: hook}
        - {position: B, selected: false, loop: latch, action: knit, after: B, loop_after: hook}
      slip:
        # a free pass: needles in B keep their loops; needles in C (and D, levers at II)
        # still knit (p. 10: "Needles in C position will knit and return to B position"),
        # and with no yarn in the feeder that drops their stitches            [verify]
        - {position: [C, D], action: knit, after: B, loop_after: hook}
        - {position: B, action: slip}
    settings:
      knit: Cam Lever on stockinet, Russel Levers at II
      tuck: Cam Lever on tuck with the needle selection on, Russel Levers at II
    tension:                 # dial steps above the swatch's setting, per yarn
      main: 0
      main+fusible: 1        # two strands in one feeder need a looser stitch; swatch both
                             # (no source gives a rule)                              [verify]
      # per kind of row, on top of the yarn's: the cast-off row 3 ~ 4 numbers looser
      # (manual p. 24) [sure]; tuck rows at the row's own dial: no source gives an offset,
      # and the latch re-formed columns are knitted as jersey at the row's dial   [verify]
      tuck: 0
      cast_off: 3
  intarsia:
    name: AG24 intarsia carriage
    tuck_cam: false          # not mentioned by any source: knit only                [verify]
    knits_ribber: false      # it runs on the main bed only                           [verify]
    verified: false
    passes:
      # cci (their SK840): the needles stay in C after its pass, each yarn laid in the
      # hooks by hand. A needle in C knits its loop off when the loop is behind the latch;
      # a loop in the hook stays there with the laid yarn (a tuck, as the hand tuck uses);
      # a needle in B is brought to C without knitting.                      [verify]
      intarsia:
        - {position: C, loop: latch, action: knit, after: C, loop_after: latch}
        - {position: C, loop: hook, action: tuck, after: C, loop_after: latch}
        - {position: B, action: slip, after: C, loop_after: latch}
        - {position: D, action: slip}
    settings:
      # cci (their SK840): a free pass over needles in B aligns them to C (upper working);
      # the yarns are laid in the hooks from the carriage side
      intarsia: >-
        intarsia carriage on the bed, the needles in C after its pass, each block's yarn laid
        in the hooks by hand from the carriage side; check that it trips the row counter
        (if not, turn the counter on by hand each row)
    tension:                 # its own dial set as the main carriage's (as the Brother
      main: 0                # KA8200 manual says: "Set the Tension Dial of the I Carriage
      main+fusible: 1        # equally to the K Carriage")                            [verify]
limits:
  tuck_loops_per_needle: 3   # a needle's hook holds 2-3 loops; one design tool caps at 3
                             # (ojolly 2023)                                           [sure]
  min_block_stitches: 1      # an intarsia block may be one stitch (a vertical crease)
  max_balls_per_row: 12      # practical limit on separate yarns laid in one row      [verify]
  max_carry_stitches: 6      # a ball's yarn is carried (floated) at most this far    [verify]
tuck_conditions:
  # The paper tucks "a row of tuck stitches along the course direction" for its horizontal
  # valleys; it does not say how. Tucks without knitting neighbours lift off easily
  # (needlesofsteel 2007/05: "you can't have two blanks together"), and heavily tucked work
  # "tends to rise up ... you will need to put weights on the work" (lacecarriage.com).
  text: >-
    a row of tucks across the crease, as the paper knits its horizontal valleys: move the claw
    weights up close under the tuck row and weight the width evenly, knit the tuck row
    slowly, and check every needle holds both loops before the knit-off row; the two end
    needles knit (the plan selects them), since an edge tuck lifts off easily
  source: >-
    paper, needlesofsteel, lacecarriage.com
  verified: false
start:
  plain_rows: 2              # main-yarn rows before row 1, outside the chart         [verify]
  steps:
    - text: >-
        bring the needles of row 1 out to holding position (D), Russel Levers at II, and, with
        the carriage on the right, wind the waste yarn round them anticlockwise starting from
        the left (the manual's cast-on by winding); thread the feeder and knit across slowly,
        push the needles out to D again and repeat until there are three or four rows, then
        hang two or three claw weights (the cast-on comb is only needed for ribber work)
      source: >-
        SK840 Knitting Manual p. 17 (cast-on by winding: needles to D, "Wind the main yarn
        round the needles in an anticlockwise direction, starting from the left", Russel
        Levers to II); machineagency ("Push out 70 needles to D position ... e-wrap ... Hang
        a few claw weights")
      verified: true
    - text: >-
        knit about 8 more rows of waste yarn
      source: >-
        waste-yarn start as in clearwaterknits.com
      verified: false
    - text: >-
        knit one row of ravel cord at a loose Stitch Dial (about 9), pulling it through by
        hand at the edges
      source: >-
        clearwaterknits.com, studymode "Machine Knitting 3a"
      verified: false
    - text: >-
        change to the main yarn: its first row holds the live loops you bind off at the end,
        when the ravel cord comes out
      source: >-
        waste-yarn start as in clearwaterknits.com
      verified: false
times_s:
  # Seconds per manual operation for the time estimate: no source gives any; these are
  # estimates, always printed as such.                                                [verify]
  pass: 10
  cross: 40
  hand_tuck: 25
  transfer: 15
  reform: 20
  reform_row: 4
  ball: 45
  carry: 15
  carriage_change: 60
  ribber_setup: 600
  couple: 30
  park_yarns: 30
  shaping: 20
  lay_yarns: 20
  cast_on_stitch: 2
  bind_off_stitch: 3
  push_needles: 15           # a range of needles moved with the needle pusher
  ease_loop: 4               # a stitch put back in its hook with the Transfer Tool
  selection_setup: 60        # the cams set and two free passes
  strand_row: 8              # each strand laid by hand, checked and untangled, per row
  lay_stitch: 0.5            # each hook a strand is laid in by hand
  weave_tail: 60             # a tail woven in
  weights: 60                # the claw weights moved up, every 12 rows
  start: 1500                # waste yarn cast on by winding, waste rows, ravel cord,
                             # plain rows
  heat_set: 2400             # heat-setting with its ladder on the swatch first
methods:
  # How each stitch or step is worked. `when`: before (between the previous row and this
  # one) or after (once the row is knitted).
  purl_ribber:
    text: >-
      the stitch moves to the opposite ribber needle before its first purl row, the ribber
      knits it in every row of the run, and it moves back to the main bed after the last one
    source: >-
      the ribber's use in the paper; alessandrina (pitch P, point to point)
    verified: true
  purl_reform:
    text: >-
      knit the column as jersey; after the run's last row drop the stitch down the column to
      the row before the run and latch it back up with the Tappet Tool, catching each ladder
      bar from the side facing you (the purl side), so it shows as purl on the front; before
      dropping a long run, put a safety pin through the stitch of the row before the run, so
      the drop stops there
    source: >-
      susanguagliumi.com (latching up, reforming from the purl side)
    verified: true
  tuck_cam:
    text: >-
      Cam Lever on tuck with the selection on: unselected needles take the yarn into their
      hooks without knitting (a tuck: the old loop stays in the hook), selected needles knit;
      the next row knits both loops off, with the Cam Lever back on stockinet, or still on
      tuck with those needles selected when that row tucks too
    source: >-
      ojolly ("moves up enough to catch a loop of new yarn, but not far enough up for
      the old stitch to fall behind the latch"); polarity: knitwords, needlesofsteel
    verified: false
  tuck_hand:
    text: >-
      with the needles in C after the intarsia carriage's pass, ease the tucking needle's old
      loop forward over the open latch into the hook with the transfer tool; lay the block's
      yarn into its hook with the others; pass the carriage: the needle keeps its old loop
      and takes the new yarn (a tuck), and the next row knits both off. Never pull a needle
      back from C with its loop behind the latch: it knits the loop off with no yarn and
      drops it
    source: >-
      cci (needles in C), mkm ("place the long loop in the open hook along with the
      newly-formed stitch"), brighton (a loop behind the latch drops)
    verified: false
  twist:
    text: >-
      cross X over Y: lift the loops of X and Y onto two transfer tools, put X's loop onto
      Y first (it shows on top on the knit side), then Y's loop onto X
    source: >-
      susanguagliumi.com ("the stitches that are returned to their needles first will
      show on the knit side")
    verified: true
  cast_on:
    text: >-
      start with waste yarn, e-wrapped from holding position D, a ravel cord and a few plain
      rows
    source: >-
      machineagency
    verified: true
  bind_off:
    text: >-
      with the main carriage on the bed (change back to it if the last row was on the AG24)
      and the main yarn threaded from the cone, knit one loose cast-off row at the Stitch Dial
      3 to 4 numbers above the main one; cut the yarn, leaving the length the plan gives
      (three times the width, and more), push the needles out to D and cast off with the
      Tappet Tool, starting on the side opposite the carriage
    source: >-
      SK840 Knitting Manual p. 24 (Cast off with Tappet Tool: the cast-off row at Stitch Dial
      3 ~ 4 numbers above the main tension, needles to D, start opposite the carriage); p. 21
      (leave the yarn end 3 times the width of the knitting)
    verified: true
  bind_off_bottom:
    text: >-
      the piece is off the needles after the top cast-off, the waste yarn still at its
      bottom: hang it back, purl side facing you, picking up the sinker loops of the first
      main-yarn row (just above the ravel cord) onto the same needles in B, one loop a
      needle; then pull the ravel cord out to drop the waste yarn; then cast those loops off
      with the Transfer Tool and a separate length of main yarn (the plan gives how much:
      three times the width), loosely, so that this edge stretches like the top one
    source: >-
      SK840 Knitting Manual p. 16 (the sinker loops of the first main row above the Ravel
      Cord picked up onto the needles first, then the Ravel Cord pulled out); p. 21 (Cast off
      with Transfer Tool, leaving the end 3 times the width of the knitting)
    verified: true
  push_to_c:
    text: >-
      push the needles in work out to upper working position C with the needle pusher, as
      the AG24's own pass leaves them; each loop slides behind its latch, where the AG24
      knits it off over the laid yarn
    source: >-
      cci (the AG24 leaves the needles in C; yarns laid in the open hooks)
    verified: false
  push_back_to_b:
    text: >-
      with the transfer tool, bring the needles back to working position B with each stitch
      replaced in its hook (a needle pushed back with its loop behind the latch drops it);
      needles in C or D knit whatever the selection says, so tucks need B
    source: >-
      SK840 Knitting Manual p. 19 (held needles back to B with a Transfer Tool, stitches
      replaced in the hooks, before pattern knitting) and p. 10 ("Needles in C position will
      knit and return to B position")
    verified: true
  knit_end_needles:
    text: >-
      the two end needles of a tuck row knit: an edge tuck lifts off easily. Push them into
      C position before the row, where they knit whatever the selection or the card says
      (the needles image selects them as well)
    source: >-
      SK840 Knitting Manual p. 10 ("Needles in C position will knit and return to B
      position"); needlesofsteel 2007/05 (edge tucks)
    verified: false
  plate_fusible:
    text: >-
      on an AG24 row of both yarns, lay the main yarn in the hooks of every needle of the
      row, from the carriage side, then lay each panel block's fusible strand in the same
      hooks over the main yarn; the pass knits both where both lie (the panels) and the main
      yarn alone in the creases. The fusible strands need no crossing: the main yarn is
      continuous
    source: >-
      cci (yarns laid in the AG24's hooks); plating two yarns in one hook as in the paper's
      panels (main + fusible held together); our method                       [verify]
    verified: false
  lay_in_fusible:
    text: >-
      with the main yarn in the feeder and the Russel Levers at II: before the row, bring
      each panel block's needles out to D, check that every latch is open (and the weaving
      brushes off), and lay its fusible strand in their hooks from the carriage side; clip a
      peg or a small weight to each new strand's tail below the bed, so the pass cannot pull
      it out of the hooks; knit slowly:
      the pass knits the D needles with both yarns and the needles in B with the main yarn
      alone, and brings the D needles back to B. Swatch it first, with a tuck row beside a
      D block: that D needles knit on a tuck row is our reading of the manual
    source: >-
      SK840 Knitting Manual p. 19 (needles in D knit back with the Russel Levers at II); no
      source describes laying a second yarn in at D                           [verify]
    verified: false
  push_crossed:
    text: >-
      a loop put back from the transfer tool lands in the hook: before knitting, push the
      needles that took one into C position, so each loop goes behind its latch (on an AG24
      row a loop left in the hook would tuck)
    source: >-
      SK840 Knitting Manual p. 32 (cables: "Before knitting, push those 6 needles into C
      position"); the loop place on the AG24 is our reading                   [verify]
    verified: false
  increase:
    text: >-
      on the carriage's side only: one needle is pushed from A to B and knitted; more are
      brought out to D and e-wrapped with the yarn (anticlockwise with the carriage on the
      right, clockwise on the left), the loops pushed back against the sinker posts, and
      knitted with the Russel Levers at II
    source: >-
      SK840 Knitting Manual p. 7 (increase 1 stitch "only on the Carriage side. Push 1 needle
      at the Carriage side from A to B position and knit 1 row"), pp. 8-9 (increasing
      several stitches on the carriage side by winding)
    verified: true
  decrease:
    text: >-
      move the edge stitch onto the next needle in with the Transfer Tool (that needle then
      knits two loops together) and put the emptied needle out of work (A)
    source: >-
      SK840 Knitting Manual p. 6 (decrease 1 stitch, on both sides of the same row);
      brighton (an empty needle left in work makes a new loop)
    verified: true
  decrease_bind_off:
    text: >-
      bind off the edge stitches with the Tappet Tool, from the edge inwards, putting the last
      loop on the next needle in, and put the emptied needles out of work (A)
    source: >-
      machineagency (latch-tool bind-off)
    verified: true
  increase_intarsia:
    text: >-
      on an intarsia-carriage row, bring the new edge needle(s) out to C with the others; on
      the carriage's side, e-wrap them with the edge block's yarn before laying it; on the
      far side, lay the edge block's yarn through its hooks as far as the edge and e-wrap the
      new needle(s) with it as the last ones (an empty needle makes no stitch); either way lay
      the yarn in their hooks as well, so the pass knits the wraps off over it
    source: >-
      cci (the intarsia carriage's needles in C, yarns laid in the hooks)
    verified: false
  transfer_to_ribber:
    text: >-
      bring the opposite ribber needle to working position (B); with a single transfer tool
      lift the stitch off the main-bed needle and put it on the ribber needle; push the
      emptied main-bed needle out of work (A), or it makes a new loop in every row
    source: >-
      brighton (emptied needles), susanguagliumi.com (bed-to-bed transfers)
    verified: false
  transfer_to_main:
    text: >-
      bring the main-bed needle back to working position (B); move the stitch from the ribber
      needle onto it with the transfer tool; push the ribber needle out of work (A)
    source: >-
      susanguagliumi.com (bed-to-bed transfers)
    verified: false
  raise_ribber:
    text: >-
      raise the ribber to working height, pitch lever on P (needles point to point) and the
      racking handle at the setting where the needles face each other exactly; every ribber
      needle out of work (A)
    source: >-
      alessandrina ("the Pitch lever on P will set up just that")
    verified: false
  lower_ribber:
    text: >-
      lower the ribber out of the way (no stitch is left on it)
    verified: false
  couple:
    text: >-
      join the ribber carriage to the main carriage with the connecting arm, and set it
      as the ribber settings say
    verified: false
  uncouple:
    text: >-
      part the ribber carriage from the main carriage and park it at the side
    verified: false
  park_yarns:
    text: >-
      drop each intarsia yarn still to be used down in front, below the bed and under the
      fabric, and clip it to the fabric there, so the main carriage's feeder and brushes
      cannot catch it; note which needle it hangs at
    source: >-
      no source found; our method
    verified: false
  unpark_yarns:
    text: >-
      unclip the parked intarsia yarns and bring each back up to the needle it hangs at
    verified: false
  lay_yarns:
    text: >-
      lay each block's yarn into the hooks of its needles by hand, starting from the
      carriage's side, and cross it over its neighbour's at every change of block so no hole
      opens between them; hold the yarns down while you pass the carriage slowly
    source: >-
      cci ("Lay the yarns inside the needle hooks starting from the carriage side")
    verified: true
  wind_held_together:
    text: >-
      wind the main yarn and the fusible yarn together into one ball (two strands side by
      side, neither twisted round the other), so they feed as one strand
    verified: false
  selection_setup:
    text: >-
      right before the first row that reads the selection since the main carriage came on
      the bed, with its yarn out of the feeder (a free pass with the yarn threaded lays a
      float across the bed): set the two Point Cams just outside the selection's outer
      needles and the Needle-1 Cam just left of the leftmost needle (Ctrl+Knit and the EC1
      count needles from it); Cam Lever to slip, make two free passes so the carriage
      memorises the cams without knitting, ending on the side the row starts from; then set
      the row counter back (the free passes trip it). Ctrl+Knit reads the Needle-1 Cam only
      on passes to the right and steps its row each time the carriage leaves the Point Cams:
      check that it shows the selection row the plan gives, and step it back if not. Watch
      the first free pass: if any needle comes forward to knit, stop, push it back to B with
      its loop in the hook and make the pass again, the Cam Lever on slip. The Cam Lever goes
      to tuck only on the tuck rows
    source: >-
      needlesofsteel 2011/08 (EC1: "do two free passes to memorise the cam positions"),
      ctrlknit src (the Needle-1 Cam read on rightward passes, a row per exit from the Point
      Cams), SK840 Knitting Manual (Point Cams, Needle-1 Cam named), lacecarriage.com (a free
      pass with the cam lever to slip)
    verified: false
yarns:
  main:
    name: main yarn (acrylic microfibre, as in the paper)
    # The loop length comes from the gauge: for relaxed plain jersey Munden's constants
    # give courses per cm = Kc / l and wales per cm = Kw / l (l, the loop length, in cm);
    # the plan takes the longer of Kw / wales and Kc / courses (13.1-13.4 mm at 3.2 x 4.1
    # per cm). metres_per_stitch is the least it takes.                       [verify]
    loop_constants: {courses: 5.5, wales: 4.2}
    metres_per_stitch: 0.012
    tail_m: 0.15               # each end of a ball, and both ends of every cut and
                               # rejoin, leave a 15 cm tail to weave in              [verify]
    crossing_m: 0.005          # per neighbouring block and row: the yarns twisted round
                               # each other at a change of block                   [estimate]
    margin: 0.15               # every ball is wound 15 % over its estimate ...
    margin_min_m: 0.5          # ... and at least 0.5 m over it                     [estimate]
    bind_off_widths: 3         # a Tappet Tool bind-off takes about 3 times the width of
                               # the needles it binds off, and more                  [verify]
  fusible:
    name: heat-fusible yarn (Grilon K85, 390 denier), knitted with the main yarn in the panels
    metres_per_stitch: 0.012
    heat_set:
      # No datasheet found: 85 C is a guess from the name. The temperature is found on the
      # panel swatch with a ladder (start low, step up, keep the lowest that sets the
      # panels); the press cloth, the pressure, the time and the ladder are ours.    [verify]
      method: >-
        lay the piece flat, purl side up, under a dry cotton press cloth, no steam; press
        straight down with firm, even pressure, lifting the iron to move it and never sliding
        it, so the stitches are not pulled out of shape
      time_s: 60               # per place pressed
      ladder_c: {start: 85, step: 10, most: 130}
      verified: false
