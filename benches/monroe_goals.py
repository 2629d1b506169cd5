"""Writes the first N goals of the Monroe corpus as `.htn` problems, for benches/instructions.sh.

Each problem is one corpus session's goal in its start state followed by the common state, as
benches/plan.rs builds them for `plan/monroe-100-goals`.

usage: python3 benches/monroe_goals.py MONROE_CORPUS_DIR N
"""

import json
import sys
from itertools import islice
from pathlib import Path


def atom(items: list[object]) -> str:
    return "(" + " ".join(str(x) for x in items) + ")"


def main() -> None:
    if len(sys.argv) != 3:
        sys.exit(__doc__.strip().splitlines()[-1])
    corpus, n = Path(sys.argv[1]), int(sys.argv[2])
    common = json.loads((corpus / "common-state.json").read_text())
    with open(corpus / "monroe-shop3.jsonl") as sessions:
        for i, line in enumerate(islice(sessions, n)):
            session = json.loads(line)
            facts = " ".join(atom(f) for f in session["init"] + common)
            print(f"(defproblem goal-{i + 1} monroe ({facts}) ({atom(session['goal'])}))")


if __name__ == "__main__":
    main()
