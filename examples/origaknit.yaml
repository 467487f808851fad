# An example project file. Put one named origaknit.yaml in a pattern folder (or any folder
# above it): `origaknit compile`, `check` and `config` take their defaults from it, and
# command-line options still win. `origaknit config PATTERN` shows the effective settings.

gauge: 32x41/10cm        # from your swatch: stitches x rows per 10 cm (or 3.2x4.1 per cm)
format: [json, txt, png]
fusible: true
# rules: my-rules.yaml   # relative to this file's folder
# machine: sk840
# vbed: kniterate        # the v-bed profile of format knitout (or a .yaml file)
# convention: origaknit
# orient: best           # or 0, 90, 180, 270; `origaknit orient PATTERN` shows the eight ways
# weights: {r: 1, min: 0.5, weak: 0.2, time: 0.1}
# strict: true           # for CI: a chart that keeps too little of its pattern fails the run

patterns:                # per-pattern overrides: paths relative to this folder, or globs
  preliminary-base.svg:
    width-mm: 120
  "fold/*.fold":
    fusible: false
