# A colour map: the default convention plus the colours of the drawing at hand.
# Use it with --convention docs/troubleshooting/my-colours.yaml
# (or `convention: my-colours.yaml` in origaknit.yaml).
extends: origaknit
colors:
  M: ["crimson"]
  V: ["royalblue"]
