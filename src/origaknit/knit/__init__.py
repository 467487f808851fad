"""The knit stage: the stitch grid laid over the sheet at the gauge, the stitch rules of the
paper's Methods applied to every crease at once, and the chart that holds the result (stitch,
yarn and unit layers), with its public JSON form."""
