"""Writing the report's blocks: one self-contained HTML page (figures embedded as PNG
data, no network needed) and, optionally, a Markdown page with its figures beside it."""

import base64
import html as H
import os
from datetime import datetime, timezone
from pathlib import Path

from .. import __version__
from ..io import output
from ..io.provenance import commit
from .page import Figure, Heading, Num, Paragraph, Table, blocks_for, folder_of_paper

STYLE = """body{font-family:sans-serif;max-width:70em;margin:1em auto;padding:0 1em;color:#222}
table{border-collapse:collapse;margin:0.5em 0}td,th{border:1px solid #ccc;padding:2px 8px;
text-align:left;font-size:0.9em}td.num{font-family:monospace}figure{margin:1em 0}
img{max-width:100%}figcaption{font-size:0.85em;color:#555}"""


def _cell_html(c):
    if isinstance(c, Num):
        return f'<td class="num" data-source="{H.escape(c.source)}">{H.escape(c.text())}</td>'
    return f"<td>{H.escape(str(c))}</td>"


def to_html(blocks, title, byline):
    parts = [f"<!doctype html><html><head><meta charset=\"utf-8\"><title>{H.escape(title)}"
             f"</title><style>{STYLE}</style></head><body><h1>{H.escape(title)}</h1>",
             f"<p>{H.escape(byline)}</p><ul>"]
    parts += [f'<li><a href="#{b.anchor}">{H.escape(b.text)}</a></li>' for b in blocks
              if isinstance(b, Heading)]
    parts.append("</ul>")
    for b in blocks:
        if isinstance(b, Heading):
            parts.append(f'<h2 id="{b.anchor}">{H.escape(b.text)}</h2>')
        elif isinstance(b, Paragraph) and b.text:
            parts.append(f"<p>{H.escape(b.text)}</p>")
        elif isinstance(b, Table):
            head = "".join(f"<th>{H.escape(h)}</th>" for h in b.header)
            rows = "".join("<tr>" + "".join(_cell_html(c) for c in r) + "</tr>" for r in b.rows)
            parts.append(f"<table><tr>{head}</tr>{rows}</table>")
        elif isinstance(b, Figure):
            data = base64.b64encode(b.image).decode()
            parts.append(f'<figure id="fig-{H.escape(b.name)}"><img alt="{H.escape(b.caption)}" '
                         f'src="data:image/png;base64,{data}"><figcaption>{H.escape(b.caption)}'
                         "</figcaption></figure>")
    parts.append("</body></html>\n")
    return "\n".join(parts)


def _cell_md(c):
    text = c.text() if isinstance(c, Num) else str(c)
    return text.replace("|", "\\|")


def to_markdown(blocks, title, byline, figure_dir, page_dir):
    lines = [f"# {title}", "", byline, ""]
    for b in blocks:
        if isinstance(b, Heading):
            lines += [f"## {b.text}", ""]
        elif isinstance(b, Paragraph) and b.text:
            lines += [b.text, ""]
        elif isinstance(b, Table) and b.rows:
            lines += ["| " + " | ".join(b.header) + " |", "|" + "---|" * len(b.header)]
            lines += ["| " + " | ".join(_cell_md(c) for c in r) + " |" for r in b.rows]
            lines.append("")
        elif isinstance(b, Figure):
            path = Path(figure_dir) / f"{b.name}.png"
            output.atomic_write(path, lambda p, data=b.image: Path(p).write_bytes(data), ".png")
            lines += [f"![{b.caption}]({os.path.relpath(path, page_dir)})", "", f"*{b.caption}*",
                      ""]
    return "\n".join(lines) + "\n"


def report_title(folders):
    """The page's title: the paper reproduced only where its folders are the paper's runs."""
    paper = [folder_of_paper(f) for f in folders]
    if all(paper):
        return "sphflume report: Tan et al. (2015) reproduced"
    if any(paper):
        return "sphflume report: Tan et al. (2015) reproduced, and other runs"
    return "sphflume report"


def write_report(folders, out_dir, markdown=None, command=None, missing=()):
    """report.html in out_dir (and the Markdown page `markdown`, its figures in
    figures/ beside it) for the run and study folders, naming the `missing` parts;
    returns the written paths."""
    blocks = blocks_for(folders, missing)
    made = datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    byline = (f"Made {made} by sphflume {__version__} (commit {commit() or 'unknown'})"
              + (f" with `{command}`" if command else "") + ".")
    title = report_title(folders)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written = [out / "report.html"]
    output.write_text(written[0], to_html(blocks, title, byline))
    if markdown:
        md = Path(markdown)
        md.parent.mkdir(parents=True, exist_ok=True)
        fig_dir = md.parent / "figures" / md.stem
        fig_dir.mkdir(parents=True, exist_ok=True)
        output.write_text(md, to_markdown(blocks, title, byline, fig_dir, md.parent))
        written.append(md)
    return written
