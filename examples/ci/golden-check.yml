# Example CI workflow (GitHub Actions syntax) for a lab that keeps a library of crease
# patterns in patterns/ and their approved charts in golden/. It fails when a change to
# origaknit or to a pattern changes any chart, and keeps the diff pictures as artifacts.
#
# Create or refresh the goldens deliberately, review, and commit them:
#   origaknit check golden patterns -r --update
name: golden charts
on: [push, pull_request]
jobs:
  check:
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
      - run: python -m pip install origaknit
      - run: origaknit check golden patterns -r -o chart-diffs
      - if: failure()
        uses: actions/upload-artifact@v4
        with:
          name: chart-diffs
          path: chart-diffs/
