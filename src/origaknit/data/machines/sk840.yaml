# Silver Reed SK840: 4.5 mm standard gauge, 200 needles (L100..L1, R1..R100; no needle 0).
name: Silver Reed SK840
needles: 200
needle_pitch_mm: 4.5
