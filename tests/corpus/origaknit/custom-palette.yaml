# custom-palette.yaml: a user colour map for origaknit's --convention (test corpus).
# Orange mountains and purple valleys, on top of Origami Simulator's colours.
description: orange mountain, purple valley, otherwise Origami Simulator's colours
extends: origami-simulator
tolerance: 30
colors:
  M: ["#ff8000"]
  V: ["#800080"]
  F: ["#c0c0c0"]
