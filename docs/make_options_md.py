"""Write the scheme option tables in docs/schemes.md, docs/schemes-wcsph.md and docs/cli.md from
the schemes' option metadata (each between ``<!-- options:NAME -->`` and ``<!-- /options -->``).
tests/unit/test_scheme_options.py fails when a table differs.   python docs/make_options_md.py"""

from __future__ import annotations

import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DOCS = ("schemes.md", "schemes-wcsph.md", "cli.md")
_BLOCK = re.compile(r"(<!-- options:(?P<name>[\w-]+) -->\n)(?P<body>.*?)(<!-- /options -->)", re.S)


def tables() -> dict[str, str]:
    """The generated text of every block, by block name (a scheme name, or ``cli``)."""
    from edacsph import schemes
    from edacsph._scheme_flags import flags_table
    from edacsph.schemes.options import markdown_table

    out = {name: markdown_table(cls.option_table()) for name, cls in schemes.SCHEMES.items()}
    out["cli"] = flags_table()
    return out


def render(text: str, generated: dict[str, str]) -> str:
    return _BLOCK.sub(lambda m: m[1] + generated[m["name"]] + m[4], text)


def main() -> int:
    generated = tables()
    for doc in DOCS:
        path = ROOT / "docs" / doc
        path.write_text(render(path.read_text(), generated))
    return 0


if __name__ == "__main__":
    sys.exit(main())
