import os
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(Path(__file__).resolve().parent))


@pytest.fixture
def root() -> Path:
    """The repository's root (its domains/ and examples/)."""
    return ROOT


def corpora() -> Path:
    """The shared corpora: $HTNC_CORPORA, else ../shared/corpora beside the clone."""
    return Path(os.environ.get("HTNC_CORPORA", ROOT.parent / "shared" / "corpora"))
