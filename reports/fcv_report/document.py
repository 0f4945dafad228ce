"""The report being written: index.md built up in order, each table written once as Markdown
(into index.md) and LaTeX (tables/<name>.tex), each chart as PNG and SVG (charts/<name>.*); and
the output folder replaced as a whole, so no chart or table of an earlier run survives."""
import os
import shutil
import tempfile

from .fmt import latex_table, markdown_table

# What a report run writes into its folder; anything else there (results.json, images/) is the
# caller's and is kept.
OWNED = ("index.md", "charts", "tables")


class Report:
    def __init__(self, folder):
        self.folder = folder
        self.charts_dir = os.path.join(folder, "charts")
        self.tables_dir = os.path.join(folder, "tables")
        os.makedirs(self.charts_dir, exist_ok=True)
        os.makedirs(self.tables_dir, exist_ok=True)
        self.md = []
        self._names = set()

    def _claim(self, name):
        if name in self._names:
            raise ValueError("report: %s written twice" % name)
        self._names.add(name)

    def heading(self, level, text):
        self.md.append("#" * level + " " + text + "\n")

    def text(self, paragraph):
        self.md.append(paragraph + "\n")

    def bullets(self, items):
        for item in items:
            self.md.append("- " + item + "\n")

    def table(self, header, rows, caption, tex=None, text_columns=3, collapsed=None):
        """One table, in index.md and (when `tex` names it) in tables/<tex>.tex. `collapsed`: a
        summary line; the Markdown table is then folded into a <details> block."""
        md = markdown_table(header, rows)
        if collapsed:
            md = "<details><summary>%s</summary>\n\n%s\n</details>\n" % (collapsed, md)
        self.md.append(md)
        if tex:
            self._claim("tables/%s.tex" % tex)
            with open(os.path.join(self.tables_dir, tex + ".tex"), "w", encoding="utf-8") as f:
                f.write(latex_table(header, rows, caption, text_columns))

    def chart(self, fig, stem, alt):
        """Saves a matplotlib figure as charts/<stem>.png and .svg and links it."""
        import matplotlib.pyplot as plt
        self._claim("charts/" + stem)
        for ext in ("png", "svg"):
            fig.savefig(os.path.join(self.charts_dir, stem + "." + ext), dpi=120, bbox_inches="tight",
                        metadata={"Date": None} if ext == "svg" else None)
        plt.close(fig)
        self.md.append("![%s](charts/%s.png)\n" % (alt, stem))
        self.md.append("[SVG](charts/%s.svg)\n" % stem)

    def write_index(self):
        with open(os.path.join(self.folder, "index.md"), "w", encoding="utf-8") as f:
            f.write("\n".join(self.md))


# ---------------------------------------------------------------- replacing the output folder

def _refuse_folder(out):
    """A folder a report must never replace (it would take the caller's files with it)."""
    real = os.path.realpath(out)
    cwd = os.path.realpath(os.getcwd())
    if real == os.path.dirname(real) or cwd == real or cwd.startswith(real + os.sep):
        return "is the current folder, one above it, or the root"
    if os.path.exists(os.path.join(real, ".git")):
        return "is a git checkout"
    return None


def _link_or_copy(src, dst):
    if os.path.isdir(src) and not os.path.islink(src):
        shutil.copytree(src, dst, symlinks=True, copy_function=_link_or_copy)
        return dst
    try:
        os.link(src, dst, follow_symlinks=False)
    except OSError:
        shutil.copy2(src, dst, follow_symlinks=False)
    return dst


def replace_folder(out, build):
    """Runs build(folder) on a fresh sibling folder of `out`, carries over the caller's entries of
    `out` (everything but OWNED, as hard links), then renames it over `out`. When build fails, `out`
    is left as it was and the sibling removed."""
    why = _refuse_folder(out)
    if why:
        from .load import ReportError
        raise ReportError("%s: --out %s; name a folder of its own" % (out, why))
    out = os.path.abspath(out)
    parent, base = os.path.split(out)
    os.makedirs(parent, exist_ok=True)
    work = tempfile.mkdtemp(prefix=".%s." % base, suffix=".tmp", dir=parent)
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(work, 0o777 & ~umask)  # mkdtemp makes it private
    try:
        build(work)
        if os.path.isdir(out):
            for name in sorted(os.listdir(out)):
                if name not in OWNED:
                    _link_or_copy(os.path.join(out, name), os.path.join(work, name))
            old = work[:-len(".tmp")] + ".old.tmp"
            os.rename(out, old)
            try:
                os.rename(work, out)
            except OSError:
                os.rename(old, out)
                raise
            shutil.rmtree(old)
        else:
            os.rename(work, out)
    except BaseException:
        shutil.rmtree(work, ignore_errors=True)
        raise
