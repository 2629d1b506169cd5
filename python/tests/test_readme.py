"""The README's Python example runs and prints what it says."""

import contextlib
import io
import os
import re

from conftest import ROOT


def test_the_readme_example_runs():
    readme = (ROOT / "README.md").read_text()
    section = readme[readme.index("## Python") :]
    example = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    assert len(example.strip().splitlines()) <= 12
    out = io.StringIO()
    cwd = os.getcwd()
    os.chdir(ROOT)
    try:
        with contextlib.redirect_stdout(out):
            exec(compile(example, "README.md", "exec"), {})
    finally:
        os.chdir(cwd)
    assert out.getvalue().splitlines() == [
        "[[['move', 'a', 'b'], ['move', 'c', 'a']]]",
        "[['!unstack', 'c', 'a'], ['!putdown', 'c'], ['!pickup', 'a'], ['!stack', 'a', 'b'], ['!pickup', 'c'], ['!stack', 'c', 'a']]",
        "[['!go', 'home', 'shop']]",
    ]
