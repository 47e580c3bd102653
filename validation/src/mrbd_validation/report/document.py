"""A tiny document model for the validation report, rendered to Markdown and to self-contained
HTML (the PNGs embedded as base64 data URIs). It knows nothing about what the report says."""

import base64
import html
import re
from pathlib import Path


class Doc:
    """Blocks: ("h", level, text) ("p", text) ("ul", [text]) ("table", header,
    rows) ("img", filename, caption) ("code", text). Inline: `code`, **bold**."""

    def __init__(self):
        self.blocks = []

    def h(self, level, text):
        self.blocks.append(("h", level, text))

    def p(self, text):
        self.blocks.append(("p", text))

    def ul(self, items):
        self.blocks.append(("ul", list(items)))

    def table(self, header, rows):
        self.blocks.append(("table", list(header), [list(map(str, r)) for r in rows]))

    def img(self, filename, caption):
        self.blocks.append(("img", str(filename), caption))

    def code(self, text):
        self.blocks.append(("code", text))

    # -- Markdown --
    def markdown(self) -> str:
        out = []
        for b in self.blocks:
            kind = b[0]
            if kind == "h":
                out.append("#" * b[1] + " " + b[2])
            elif kind == "p":
                out.append(b[1])
            elif kind == "ul":
                out.append("\n".join(f"- {item}" for item in b[1]))
            elif kind == "table":
                cell = lambda s: s.replace("|", "\\|").replace("\n", " ")  # noqa: E731
                lines = [
                    "| " + " | ".join(cell(c) for c in b[1]) + " |",
                    "|" + "|".join("---" for _ in b[1]) + "|",
                ]
                lines += ["| " + " | ".join(cell(c) for c in r) + " |" for r in b[2]]
                out.append("\n".join(lines))
            elif kind == "img":
                out.append(f"![{b[2]}]({b[1]})\n\n*{b[2]}*")
            elif kind == "code":
                out.append("```\n" + b[1].rstrip("\n") + "\n```")
        return "\n\n".join(out) + "\n"

    # -- HTML --
    @staticmethod
    def _inline(text):
        s = html.escape(text, quote=False)
        s = re.sub(r"`([^`]+)`", r"<code>\1</code>", s)
        return re.sub(r"\*\*([^*]+)\*\*", r"<strong>\1</strong>", s)

    def html(self, title, image_dir) -> str:
        parts = []
        for b in self.blocks:
            kind = b[0]
            if kind == "h":
                slug = re.sub(r"[^a-z0-9]+", "-", b[2].lower()).strip("-")
                parts.append(f'<h{b[1]} id="{slug}">{self._inline(b[2])}</h{b[1]}>')
            elif kind == "p":
                parts.append(f"<p>{self._inline(b[1])}</p>")
            elif kind == "ul":
                parts.append("<ul>" + "".join(f"<li>{self._inline(i)}</li>" for i in b[1]) + "</ul>")
            elif kind == "table":
                head = "".join(f"<th>{self._inline(c)}</th>" for c in b[1])
                body = "".join(
                    "<tr>"
                    + "".join(f'<td class="{_css_class(c)}">{self._inline(c)}</td>' for c in r)
                    + "</tr>"
                    for r in b[2]
                )
                parts.append(f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>")
            elif kind == "img":
                data = base64.b64encode((Path(image_dir) / b[1]).read_bytes()).decode("ascii")
                parts.append(
                    f'<figure><img alt="{html.escape(b[2])}" '
                    f'src="data:image/png;base64,{data}"><figcaption>'
                    f"{self._inline(b[2])}</figcaption></figure>"
                )
            elif kind == "code":
                parts.append(f"<pre>{html.escape(b[1])}</pre>")
        style = (
            "body{font-family:sans-serif;max-width:90em;margin:2em auto;padding:0 1em;"
            "line-height:1.45}table{border-collapse:collapse;font-size:85%;margin:.6em 0}"
            "td,th{border:1px solid #bbb;padding:2px 6px;vertical-align:top}"
            "th{background:#eee}code,pre{background:#f4f4f4}pre{padding:.6em;overflow-x:auto}"
            "img{max-width:100%}figure{margin:1em 0}figcaption{font-style:italic}"
            "td.agrees{background:#dff0d8}td.within{background:#fcf8e3}"
            "td.differs{background:#f2dede}"
        )
        return (
            '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
            f"<title>{html.escape(title)}</title><style>{style}</style></head><body>\n"
            + "\n".join(parts)
            + "\n</body></html>\n"
        )


def _css_class(cell):
    return {"agrees": "agrees", "within x2": "within", "residual": "within", "differs": "differs"}.get(
        cell, ""
    )
