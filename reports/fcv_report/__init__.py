"""fcv's report generator: paper-style tables and charts of an `fcv run` result file.

    PYTHONPATH=reports /usr/bin/python3 -m fcv_report RESULTS.json --out DIR [--bench GBENCH.json ...]

Modules: load (reading and partitioning records), metrics (error metrics as the records
describe them), fmt (numbers and tables, Markdown and LaTeX from one call), analysis (Pareto
front, power-law fit), charts, document (the report and its output folder), sections (one
module per technique, found by name; generic for the others), cli (main). See reports/README.md.
"""
