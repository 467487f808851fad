"""Tools over the pipeline, each a library call behind one command: gauge swatches and the
gauge from their counts, lint, info, explain, the replay of a plan file, and pattern
generation."""
