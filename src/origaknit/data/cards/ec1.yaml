# An EC1 mylar sheet for the Silver Reed electronic pattern reader EC1 (SK840 family): 60
# stitches wide, squares marked with the sheet pen. Sizes and marking polarity to be checked.
name: EC1 mylar sheet (60 stitches)
kind: mylar
stitches: 60                 # columns                                             [sure]
period_must_divide: false    # the EC1 is set to the pattern's width (1-60)        [verify]
min_rows: 1
overlap_rows: 0
read_offset_rows: 0          # mark the start row with the sheet's row guide       [verify]
hole_means: knit             # a marked square selects the needle; as for the electronic
                             # selection, a selected needle knits with cam T        [verify]
mirror: false                #                                                     [verify]
column_pitch_mm: 3.0         #                                                     [verify]
row_pitch_mm: 3.0            #                                                     [verify]
hole_diameter_mm: 2.4        # drawn as a filled square of this size               [verify]
side_margin_mm: 15.0         #                                                     [verify]
end_margin_mm: 15.0          #                                                     [verify]
verified: false
