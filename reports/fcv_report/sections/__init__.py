"""Report sections, one module per technique: sections/<name>.py, where <name> is the "section"
of the technique's descriptor in the result file (default: the technique's name). A technique
without a module gets the generic one (its table, speed-versus-error charts, sweeps and growth),
so a new technique needs no report code. A section module has

    render(report, ctx, technique, records)

with `report` a document.Report, `ctx` the cli.Context (the results document, the technique
descriptors, the variants' chart styles) and `records` the technique's records in file order."""
import importlib
import re


def find(name):
    """The section module called `name`, or the generic one when there is none."""
    module = re.sub(r"[^A-Za-z0-9_]", "_", name or "")
    if module and not module.startswith("_"):
        try:
            return importlib.import_module("." + module, __name__)
        except ModuleNotFoundError as e:
            if e.name != "%s.%s" % (__name__, module):
                raise  # the section exists but imports something missing
    return importlib.import_module(".generic", __name__)
