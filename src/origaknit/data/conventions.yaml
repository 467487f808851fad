# SVG colour conventions: which stroke colour means which crease assignment.
# Assignments are FOLD's letters: B border, M mountain, V valley, F flat, U unassigned,
# C cut, J join. In every convention a data-assignment="M" (etc.) attribute on the element
# wins over its colour. A stroke matches the nearest listed colour within `tolerance`
# (Euclidean distance in 0-255 RGB), so #fe0000 and rgb(250,5,5) are still red.
origaknit:
  description: >-
    Origami Simulator's colours (black border, red mountain, blue valley, green cut,
    yellow or grey flat, magenta unassigned) plus cyan for join. The default.
  tolerance: 40
  colors:
    B: ["#000000"]
    M: ["#ff0000"]
    V: ["#0000ff"]
    C: ["#00ff00", "#008000"]
    F: ["#ffff00", "#808080"]
    U: ["#ff00ff"]
    J: ["#00ffff"]
