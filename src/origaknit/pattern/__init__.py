"""The crease model: a pattern as mm segments with their assignments (mountain, valley,
border, join...), cleaned up (snapped, merged, extended), its sheet outline found, sized,
oriented on the machine, and its seams paired. What every reader produces and every later
stage reads."""
