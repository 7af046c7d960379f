"""Every entry of the bad-input catalogue fails with its clear message, and docs/errors.md lists
them all (regenerate it with: python docs/make_errors_md.py)."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest
from error_catalogue import CATALOGUE, CLI_CATALOGUE

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize("entry", CATALOGUE, ids=[e.id for e in CATALOGUE])
def test_bad_input_gets_clear_error(entry, tmp_path):
    with pytest.raises(entry.exc, match=entry.match):
        entry.call(tmp_path)


@pytest.mark.parametrize("ident,argv,code,msg", CLI_CATALOGUE, ids=[c[0] for c in CLI_CATALOGUE])
def test_cli_bad_input_one_line(ident, argv, code, msg, tmp_path):
    proc = subprocess.run(
        [sys.executable, "-m", "edacsph.cli", *argv, "-d", str(tmp_path / "o")],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert proc.returncode == code
    assert msg in proc.stderr
    assert "Traceback" not in proc.stderr
    assert proc.stderr.count("\n") == 1, proc.stderr  # one line


def test_catalogue_is_documented():
    doc = (ROOT / "docs" / "errors.md").read_text()
    ids = [e.id for e in CATALOGUE] + [c[0] for c in CLI_CATALOGUE]
    assert len(ids) >= 50 and len(set(ids)) == len(ids)
    missing = [i for i in ids if not re.search(rf"`{re.escape(i)}`", doc)]
    assert not missing, f"docs/errors.md lacks {missing}; run python docs/make_errors_md.py"
