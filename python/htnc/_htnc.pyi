"""The extension module: sources as (name, text) pairs, answers as the CLI's JSON built as dicts and lists."""

from typing import Any, Callable, Dict, Iterable, List, Optional, Set, Tuple

__version__: str

Text = Tuple[str, str]

class HtncError(Exception):
    code: Optional[str]
    message: str
    labels: List[Dict[str, Any]]
    severity: str
    help: Optional[str]
    file: str
    rendered: str
    diagnostics: List[Dict[str, Any]]

class Domain:
    @property
    def name(self) -> str: ...
    @property
    def source_name(self) -> str: ...
    def explain(
        self,
        observations: Text,
        parsimony: str,
        max_covers: int,
        timeout: Optional[float],
        max_nodes: Optional[int],
        max_interleave: Optional[int],
        prefix: bool,
        problem: Optional[Text],
        problem_name: Optional[str],
        priors: Optional[Text],
    ) -> Dict[str, Any]: ...
    def recognize(
        self,
        observations: Text,
        priors: Optional[Text],
        top: int,
        timeout: Optional[float],
        common_state: Optional[str],
        max_interleave: Optional[int],
    ) -> Dict[str, Any]: ...
    def plan(
        self,
        problem: Text,
        name: Optional[str],
        plans: int,
        seed: Optional[int],
        timeout: Optional[float],
        max_depth: Optional[int],
        final_state: bool,
    ) -> Dict[str, Any]: ...
    def causes(self) -> Dict[str, Any]: ...
    def planner(self) -> Dict[str, Any]: ...
    def imitate(
        self, demo: Text, scene: Text, demo_scene: Optional[Text], profile: Optional[Text], timeout: Optional[float]
    ) -> Dict[str, Any]: ...
    def evaluate(
        self,
        corpus: str,
        common_state: Optional[str],
        limit: Optional[int],
        skip: int,
        timeout_per_session: Optional[float],
        jobs: int,
    ) -> Dict[str, Any]: ...

def compile(
    name: str, text: str, hooks: Optional[Dict[str, Tuple[Callable[..., Any], str, Any]]] = None
) -> Tuple[Domain, List[Tuple[str, str]]]: ...
def copct_explain(
    causes: Callable[[Tuple[Any, ...]], Iterable[Any]],
    w: Tuple[Any, ...],
    m: Optional[int],
    verbose: bool,
    timeout: Optional[float],
    max_tlcovs: int,
    covers: bool,
) -> Tuple[str, List[Tuple[Any, ...]], Dict[Tuple[int, int], Set[Any]]]: ...
