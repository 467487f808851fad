# SVG conventions: which stroke means which crease assignment. Choose one with
# --convention NAME (or `convention:` in origaknit.yaml), or give the path of a .yaml file
# holding ONE entry of the same structure as those below (its keys at the top level).
#
# Assignments are FOLD's letters: B border, M mountain, V valley, F flat, U unassigned,
# C cut, J join. In every convention a data-assignment="M" (etc., any case) attribute on the
# element or a group around it wins over its stroke.
#
# Keys of an entry:
#   description  one line for people.
#   tolerance    a stroke matches the nearest listed colour within this Euclidean distance in
#                0-255 RGB, so #fe0000 and rgb(250,5,5) are still red (default 40).
#   colors       assignment -> list of colours (hex, rgb(), hsl() or CSS names).
#   otherwise    optional: the assignment of a colour that matches nothing. Without it such
#                colours are an error that lists each one once.
#   fold_angle   where the fold angle comes from: stroke-opacity (1 = 180 deg), opacity
#                (opacity x stroke-opacity, as Origami Simulator's importer reads it) or none.
#                A data-foldAngle attribute wins.
#   dashes       instead of colours: {solid: M, dashed: V} reads the dash pattern.
#   outline      with dashes: bounding-box (see `print`).
#   extends      user files only: start from this shipped preset and add (or redefine) the
#                colours listed.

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

origami-simulator:
  # Exactly the six colours Origami Simulator's SVG importer accepts (js/pattern.js): it
  # calls yellow lines "triangulation" (facets: flat) and magenta "hinges" (undriven
  # creases: unassigned); the CSS keyword green (#008000) also means cut there.
  description: >-
    Origami Simulator's importer: black border, red mountain, blue valley, green cut,
    yellow facet (flat), magenta hinge (unassigned); opacity x stroke-opacity gives the
    fold angle.
  tolerance: 40
  fold_angle: opacity
  colors:
    B: ["#000000"]
    M: ["#ff0000"]
    V: ["#0000ff"]
    C: ["#00ff00", "#008000"]
    F: ["#ffff00"]
    U: ["#ff00ff"]

rabbit-ear:
  # Rabbit Ear's default palette (src/fold/colors.js) plus the Origami Simulator-like
  # colours it also writes (#f00, #00f, #888, #ff0, #0f0, #f0f); like its importer, yellow
  # is join. Its exports carry data-assignment (often lower case), which wins.
  description: >-
    Rabbit Ear: black border, crimson/red mountain, royalblue/blue valley, lightgray/grey
    flat, gold/yellow join, limegreen/green cut, orchid/magenta unassigned.
  tolerance: 40
  colors:
    B: ["black"]
    M: ["crimson", "#ff0000"]
    V: ["royalblue", "#0000ff"]
    F: ["lightgray", "#888888"]
    J: ["gold", "#ffff00"]
    C: ["limegreen", "#00ff00"]
    U: ["orchid", "#ff00ff"]

flat-folder:
  # Flat-Folder's SVG importer (src/io.js): red M, blue V, gray F, black B, and any other
  # colour unassigned (its examples draw unassigned creases green).
  description: >-
    Flat-Folder: red mountain, blue valley, gray flat, black border, any other colour
    unassigned.
  tolerance: 40
  otherwise: U
  colors:
    M: ["#ff0000"]
    V: ["#0000ff"]
    F: ["#808080"]
    B: ["#000000"]

print:
  # For scanned or printed diagrams, where every line is the same colour: a stroke with a
  # dash pattern (stroke-dasharray other than none or all zeros, from the attribute,
  # style="", a <style> rule or a group around it) is a valley, a solid stroke a mountain.
  # The outline: a printed diagram draws the sheet's edge as a solid line too, and a crease
  # never runs along the edge of the sheet, so solid strokes that lie along the bounding box
  # of the whole drawing are the border (B). A sheet that is not a rectangle needs
  # data-assignment="B" on its outline; without any outline the bounding box is knitted,
  # with a warning. Colour is ignored (but a stroke of none is not drawn).
  description: >-
    Printed diagrams: dashed = valley, solid = mountain; solid lines along the drawing's
    bounding box are the outline.
  tolerance: 0
  fold_angle: none
  dashes: {solid: M, dashed: V}
  outline: bounding-box
