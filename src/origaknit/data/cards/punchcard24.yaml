# A 24-stitch punchcard for Silver Reed (Singer/Studio) punchcard machines (SK280, SK321,
# Studio 360K). Dimensions are those of standard blank cards; check yours before punching.
name: 24-stitch punchcard
kind: punchcard
stitches: 24                 # columns: the needle repeat                          [sure]
period_must_divide: true     # the card repeats every 24 needles across the bed     [sure]
min_rows: 36                 # a card shorter than this cannot rotate on the reader [verify]
overlap_rows: 2              # rows repeated at each end so the ends overlap to join [sure]
read_offset_rows: 5          # the row read is this many rows below the visible one [verify]
hole_means: knit             # with cam T, a hole knits and a blank tucks           [sure]
mirror: false                # punch the card as the knit-side chart reads: the reader
                             # mirrors it onto the bed, as the chart is mirrored    [verify]
column_pitch_mm: 5.0         #                                                     [verify]
row_pitch_mm: 5.0            #                                                     [verify]
hole_diameter_mm: 3.5        #                                                     [verify]
side_margin_mm: 11.0         # each side, with the sprocket holes                  [verify]
end_margin_mm: 10.0          # above the first and below the last row              [verify]
verified: false
