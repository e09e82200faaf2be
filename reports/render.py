"""A tiny document model rendered twice: Markdown and one self-contained HTML
page (tables inline, images as base64 data URIs, no external files)."""
import base64
import html
import io
import os


class Doc:
    def __init__(self, title):
        self.title = title
        self.blocks = []  # (kind, payload)

    def h(self, level, text):
        self.blocks.append(("h", (level, text)))

    def p(self, text):
        self.blocks.append(("p", text))

    def note(self, text):
        self.blocks.append(("note", text))

    def table(self, df, caption=None, index=True):
        """df: a pandas DataFrame (cells rendered with str())."""
        self.blocks.append(("table", (df, caption, index)))

    def image(self, fig, name, caption, dpi=110):
        """fig: a matplotlib figure; kept as PNG bytes and written as name.png."""
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=dpi, bbox_inches="tight")
        self.blocks.append(("img", (name, buf.getvalue(), caption)))

    def pre(self, text):
        self.blocks.append(("pre", text))

    # --- output -----------------------------------------------------------
    @staticmethod
    def _cells(df, index):
        if index:
            df = df.reset_index()
        cols = [" / ".join(str(x) for x in c if str(x)) if isinstance(c, tuple) else str(c) for c in df.columns]
        rows = [[_fmt(v) for v in row] for row in df.itertuples(index=False)]
        return cols, rows

    def markdown(self, image_dir="."):
        out = [f"# {self.title}", ""]
        for kind, x in self.blocks:
            if kind == "h":
                out += ["#" * (x[0] + 1) + " " + x[1], ""]
            elif kind == "p":
                out += [x, ""]
            elif kind == "note":
                out += ["> " + x, ""]
            elif kind == "pre":
                out += ["```", x, "```", ""]
            elif kind == "table":
                df, cap, index = x
                if cap:
                    out += [f"*{cap}*", ""]
                if df is None or len(df) == 0:
                    out += ["(no rows)", ""]
                    continue
                cols, rows = self._cells(df, index)
                out.append("| " + " | ".join(c.replace("|", "\\|") for c in cols) + " |")
                out.append("|" + "---|" * len(cols))
                for r in rows:
                    out.append("| " + " | ".join(c.replace("|", "\\|") for c in r) + " |")
                out.append("")
            elif kind == "img":
                name, _, cap = x
                out += [f"![{cap}]({os.path.join(image_dir, name + '.png')})", "", f"*{cap}*", ""]
        return "\n".join(out) + "\n"

    def html(self):
        e = html.escape
        out = ["<!DOCTYPE html><html><head><meta charset='utf-8'>", f"<title>{e(self.title)}</title>",
               "<style>body{font-family:sans-serif;max-width:1200px;margin:2em auto;padding:0 1em;color:#222}"
               "table{border-collapse:collapse;margin:.5em 0 1.5em;font-size:13px}"
               "th,td{border:1px solid #bbb;padding:3px 8px;text-align:right}th{background:#eef}"
               "td:first-child,th:first-child{text-align:left}caption{caption-side:top;text-align:left;"
               "font-style:italic;padding:4px 0}.note{background:#fff8e0;border-left:4px solid #e0b000;"
               "padding:6px 10px}img{max-width:100%}figure{margin:1em 0}pre{background:#f4f4f4;padding:8px;"
               "overflow-x:auto}figcaption{font-style:italic;font-size:13px}</style></head><body>",
               f"<h1>{e(self.title)}</h1>"]
        for kind, x in self.blocks:
            if kind == "h":
                out.append(f"<h{x[0] + 1}>{e(x[1])}</h{x[0] + 1}>")
            elif kind == "p":
                out.append(f"<p>{e(x)}</p>")
            elif kind == "note":
                out.append(f"<p class='note'>{e(x)}</p>")
            elif kind == "pre":
                out.append(f"<pre>{e(x)}</pre>")
            elif kind == "table":
                df, cap, index = x
                if df is None or len(df) == 0:
                    out.append(f"<p><i>{e(cap or '')}</i>: (no rows)</p>")
                    continue
                cols, rows = self._cells(df, index)
                t = ["<table>"] + ([f"<caption>{e(cap)}</caption>"] if cap else [])
                t.append("<tr>" + "".join(f"<th>{e(c)}</th>" for c in cols) + "</tr>")
                for r in rows:
                    t.append("<tr>" + "".join(f"<td>{e(c)}</td>" for c in r) + "</tr>")
                out.append("".join(t) + "</table>")
            elif kind == "img":
                name, png, cap = x
                b64 = base64.b64encode(png).decode()
                out.append(f"<figure><img alt='{e(cap)}' src='data:image/png;base64,{b64}'>"
                           f"<figcaption>{e(cap)}</figcaption></figure>")
        out.append("</body></html>")
        return "\n".join(out) + "\n"

    def write(self, out_dir, stem="report"):
        """Writes STEM.md, STEM.html and the images (for the Markdown) into out_dir."""
        os.makedirs(out_dir, exist_ok=True)
        img_dir = os.path.join(out_dir, "img")
        for kind, x in self.blocks:
            if kind == "img":
                os.makedirs(img_dir, exist_ok=True)
                with open(os.path.join(img_dir, x[0] + ".png"), "wb") as f:
                    f.write(x[1])
        md, ht = os.path.join(out_dir, stem + ".md"), os.path.join(out_dir, stem + ".html")
        with open(md, "w") as f:
            f.write(self.markdown("img"))
        with open(ht, "w") as f:
            f.write(self.html())
        return md, ht


def _fmt(v):
    if v is None:
        return ""
    if isinstance(v, float):
        if v != v:
            return "–"
        if abs(v) >= 1e6:
            return f"{v:.3g}"
        if v == int(v):
            return f"{int(v)}"
        if abs(v) >= 100:
            return f"{v:.0f}"
        if abs(v) >= 1:
            return f"{v:.1f}"
        return f"{v:.3g}"
    return str(v)
