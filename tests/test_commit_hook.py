"""The commit-msg hook (.githooks/commit-msg) keeps commit subjects to 72 characters."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

HOOK = Path(__file__).resolve().parent.parent / ".githooks" / "commit-msg"


def _run(tmp_path, message: str) -> subprocess.CompletedProcess:
    path = tmp_path / "COMMIT_EDITMSG"
    path.write_text(message)
    return subprocess.run(["sh", str(HOOK), str(path)], capture_output=True, text=True)


@pytest.mark.skipif(shutil.which("sh") is None, reason="no POSIX shell")
def test_a_subject_of_72_characters_passes_and_73_is_refused(tmp_path):
    assert _run(tmp_path, "a" * 72 + "\n\n" + "b" * 300 + "\n").returncode == 0
    refused = _run(tmp_path, "a" * 73 + "\n")
    assert refused.returncode == 1
    assert "73 characters" in refused.stderr


@pytest.mark.skipif(shutil.which("sh") is None, reason="no POSIX shell")
def test_comment_lines_before_the_subject_are_not_the_subject(tmp_path):
    assert _run(tmp_path, "# " + "c" * 100 + "\nshort subject\n").returncode == 0
