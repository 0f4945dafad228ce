"""Formatting: numbers, sizes, file names, and tables written as Markdown and LaTeX from one
description (a header and rows of cells; a `Strong` cell stands out in both)."""
import os
import re

DASH = "–"


class Strong(str):
    """A table cell that must stand out (over budget, a fallback, non-finite output):
    **bold** in Markdown, \\textbf in LaTeX."""


def fmt_ms(x):
    return "%.3g" % x if x is not None else DASH


def fmt_ratio(x):
    return "%.2f×" % x if x is not None else DASH


def fmt_met(ok):
    """A target's "Met" cell: yes, **no** (bold), or a dash when it was not measured (None)."""
    return DASH if ok is None else ("yes" if ok else "**no**")


def fmt_count(n):
    return "{:,}".format(int(round(n))) if n is not None else DASH


def fmt_bytes(b):
    if b is None:
        return DASH
    units = ["B", "KiB", "MiB", "GiB", "TiB"]
    u = 0
    b = float(b)
    while b >= 1024 and u < len(units) - 1:
        b /= 1024
        u += 1
    return "%.0f %s" % (b, units[u]) if u == 0 else "%.1f %s" % (b, units[u])


def fmt_size(size):
    """A record's dataset_size: volume dims, mesh points and cells, or table rows and columns."""
    if not isinstance(size, dict):
        return DASH
    if "dims" in size:
        return "×".join(str(d) for d in size["dims"])
    if "points" in size:
        return "%d points, %d cells" % (size["points"], size.get("cells", 0))
    if "rows" in size:
        return "%d rows × %d columns" % (size["rows"], size.get("columns", 0))
    return DASH


def file_stem(s):
    """A chart or table file name from a technique, data set or sweep name (paths: their stem)."""
    if "/" in s:
        s = os.path.splitext(os.path.basename(s))[0]
    return re.sub(r"[^A-Za-z0-9_.@-]", "_", s)


_TEX_SPECIALS = {"\\": r"\textbackslash{}", "&": r"\&", "%": r"\%", "$": r"\$", "#": r"\#", "_": r"\_",
                 "{": r"\{", "}": r"\}", "~": r"\textasciitilde{}", "^": r"\textasciicircum{}",
                 "×": r"$\times$", "–": "--"}
_TEX_RE = re.compile("|".join(re.escape(k) for k in _TEX_SPECIALS))


def tex_escape(s):
    """Text for LaTeX: each special character replaced once (one pass, so no escape is re-escaped)."""
    return _TEX_RE.sub(lambda m: _TEX_SPECIALS[m.group(0)], str(s))


def md_cell(c):
    s = str(c).replace("\n", " ").replace("|", "\\|")
    return "**%s**" % s if isinstance(c, Strong) else s


def tex_cell(c):
    s = tex_escape(c)
    return r"\textbf{%s}" % s if isinstance(c, Strong) else s


def markdown_table(header, rows):
    out = ["| " + " | ".join(md_cell(h) for h in header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    out += ["| " + " | ".join(md_cell(c) for c in row) + " |" for row in rows]
    return "\n".join(out) + "\n"


def latex_table(header, rows, caption, text_columns=3):
    """A booktabs table: the first `text_columns` columns left-aligned, the others right-aligned."""
    cols = "l" * text_columns + "r" * (len(header) - text_columns)
    out = [r"\begin{table}[t]", r"\centering", r"\begin{tabular}{%s}" % cols, r"\toprule",
           " & ".join(tex_cell(h) for h in header) + r" \\", r"\midrule"]
    out += [" & ".join(tex_cell(c) for c in row) + r" \\" for row in rows]
    out += [r"\bottomrule", r"\end{tabular}", r"\caption{%s}" % tex_escape(caption), r"\end{table}"]
    return "\n".join(out) + "\n"
