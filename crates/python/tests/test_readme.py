"""The README's "From Python" example runs as shown and prints what the README shows."""

import re
import subprocess
import sys

import pytest
from conftest import REPO

NUMBER = re.compile(r"-?\d+\.?\d*(?:e[-+]?\d+)?")


def readme_blocks(heading):
    section = (REPO / "README.md").read_text().split(heading, 1)[1]
    # [prose, "python\n<code>", prose, "text\n<output>", ...]
    parts = section.split("```")
    return parts[1].removeprefix("python\n"), parts[3].removeprefix("text\n")


def test_the_readme_python_example_prints_what_the_readme_shows():
    code, shown = readme_blocks("### From Python")
    assert "import mshgnn" in code
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=REPO)
    assert done.returncode == 0, done.stderr
    # The same text, numbers within 1e-5 relative: another CPU's SIMD kernels may round the
    # last digits differently from the machine that wrote the README.
    words = lambda text: NUMBER.sub("#", text).split()
    assert words(done.stdout) == words(shown)
    got = [float(x) for x in NUMBER.findall(done.stdout)]
    want = [float(x) for x in NUMBER.findall(shown)]
    assert got == pytest.approx(want, rel=1e-5, abs=1e-8)
