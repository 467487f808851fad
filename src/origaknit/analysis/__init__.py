"""Fold analysis: what a compiled chart will do once knitted, as the paper measured it (the
Table I fold report), the eight ways a sheet can lie on the machine scored by it, and the
cells two charts differ in. A stage the compiler may call (``--orient best``); it compiles
nothing itself, but is handed the compiler's function to try each orientation with."""
