"""htnc from Python: compile an HTN domain once, then explain observed actions (EXPLAIN, by
parsimonious covering), plan problems (SHOP2 semantics) and imitate demonstrations.

Results are the plain dicts and lists of the CLI's JSON output (``htnc explain --format json``
and so on), with the same keys. Diagnostics raise :class:`HtncError`; warnings are issued as
:class:`HtncWarning`. ``htnc.copct`` is a drop-in for the copct module.
"""

from __future__ import annotations

import json
import math
import os
import re
import warnings
from pathlib import Path
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Union

from . import _htnc
from ._htnc import HtncError

__all__ = ["Domain", "HtncError", "HtncWarning", "load", "imitate", "evaluate", "__version__"]
__version__: str = _htnc.__version__

#: A source: a path (``str`` without parentheses or braces, or ``os.PathLike``) or the text.
SourceLike = Union[str, "os.PathLike[str]"]
#: Observations: a dict or list (the JSON form), a JSON or s-expression string, or a path.
ObservationsLike = Union[Mapping[str, Any], Sequence[Any], str, "os.PathLike[str]"]
#: ``{"name": (callable, "test" | "function", arity)}``; arity is a count or a (min, max) pair.
HooksLike = Mapping[str, Tuple[Callable[..., Any], str, Union[int, Tuple[int, Optional[int]]]]]


class HtncWarning(UserWarning):
    """A warning from htnc's checks (the rendered diagnostic is the message; the JSON of it,
    as ``htnc check --format json`` prints it, is ``diagnostic``)."""

    def __init__(self, rendered: str, diagnostic: Dict[str, Any]):
        super().__init__(rendered)
        self.diagnostic = diagnostic


def _is_text(s: str) -> bool:
    """A string is the text itself, not a path, when it opens with `(`, `;`, `{` or `[`."""
    head = s.lstrip()
    return head[:1] in ("(", ";", "{", "[") or "\n" in s


def _source(obj: Any, what: str, default_name: str) -> Tuple[str, str]:
    """(name, text) of a path, a text, or (for JSON inputs) a dict or list."""
    if isinstance(obj, os.PathLike):
        path = os.fspath(obj)
        return path, Path(path).read_text(encoding="utf-8")
    if isinstance(obj, str):
        if _is_text(obj):
            return default_name, obj
        return obj, Path(obj).read_text(encoding="utf-8")
    if isinstance(obj, (Mapping, list, tuple)):
        return default_name, json.dumps(obj)
    raise TypeError(f"{what} must be a path, a text, or (JSON) a dict or list, not {type(obj).__name__}")


def _path(obj: Union[str, "os.PathLike[str]", None]) -> Optional[str]:
    return None if obj is None else os.fspath(obj)


def _warn(pairs: List[Tuple[str, str]]) -> None:
    for rendered, diagnostic in pairs:
        warnings.warn(HtncWarning(rendered, json.loads(diagnostic)), stacklevel=3)


_SYMBOL = re.compile(r"^[^\s()\";']+$")


def _term(value: Any, where: str) -> str:
    """A fact's or task's argument written in htnc's language (lists through `list`)."""
    if isinstance(value, bool):
        raise ValueError(f"{where}: a truth value cannot be an argument (use a symbol)")
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            raise ValueError(f"{where}: {value} is not a finite number")
        return repr(value)
    if isinstance(value, str):
        if not _SYMBOL.match(value) or value.startswith("?") or value[0].isdigit():
            raise ValueError(f"{where}: {value!r} cannot be written as a symbol")
        return value
    if isinstance(value, (list, tuple)):
        return "(list" + "".join(" " + _term(v, where) for v in value) + ")"
    raise ValueError(f"{where}: a {type(value).__name__} cannot be an argument")


def _atom(item: Any, where: str) -> str:
    if isinstance(item, str):
        item = [item]
    if not isinstance(item, (list, tuple)) or not item or not isinstance(item[0], str):
        raise ValueError(f"{where}: expected [NAME, ARG, ...], got {item!r}")
    name = item[0]
    if not _SYMBOL.match(name):
        raise ValueError(f"{where}: {name!r} cannot be a name")
    return "(" + " ".join([name] + [_term(a, where) for a in item[1:]]) + ")"


class Domain:
    """A domain compiled to its planner table and its CAUSES table."""

    def __init__(self, compiled: "_htnc.Domain", path: Optional[str] = None):
        self._compiled = compiled
        self._path = path

    @property
    def name(self) -> str:
        """The domain's name."""
        return self._compiled.name

    def __repr__(self) -> str:
        return f"<htnc.Domain {self.name} from {self._compiled.source_name}>"

    def explain(
        self,
        observations: ObservationsLike,
        parsimony: str = "min-cardinality",
        max_covers: Optional[int] = None,
        timeout: Optional[float] = None,
        *,
        max_nodes: Optional[int] = None,
        max_interleave: Optional[int] = None,
        prefix: bool = False,
        problem: Optional[SourceLike] = None,
        problem_name: Optional[str] = None,
        priors: Optional[SourceLike] = None,
    ) -> Dict[str, Any]:
        """``htnc explain --format json``: the top-level covers of the observations, pruned by
        ``parsimony`` (``top-level``, ``min-cardinality``, ``irredundancy``, ``max-depth``,
        ``minimax-depth``, ``min-forest-size``, ``max-forest-size``, ``min-parameters``,
        ``most-probable``). ``max_covers`` bounds the covers listed (default 1000, as the CLI;
        the counts stay exact); ``timeout`` is in seconds; ``priors`` (a file of ``htnc priors``)
        weighs ``most-probable``. Ctrl-C raises KeyboardInterrupt."""
        obs = _source(observations, "observations", "<observations>")
        prob = None if problem is None else _source(problem, "problem", "<problem>")
        return self._compiled.explain(
            obs,
            parsimony,
            1000 if max_covers is None else max_covers,
            timeout,
            max_nodes,
            max_interleave,
            prefix,
            prob,
            problem_name,
            None if priors is None else _source(priors, "priors", "<priors>.json"),
        )

    def recognize(
        self,
        observations: ObservationsLike,
        priors: Optional[SourceLike] = None,
        top: int = 10,
        timeout: Optional[float] = None,
        *,
        common_state: Union[str, "os.PathLike[str]", None] = None,
        max_interleave: Optional[int] = None,
    ) -> Dict[str, Any]:
        """``htnc recognize --format json``: the goals a plan prefix may serve, most probable
        first (``priors`` from ``htnc priors``; uniform method choice without)."""
        return self._compiled.recognize(
            _source(observations, "observations", "<observations>"),
            None if priors is None else _source(priors, "priors", "<priors>.json"),
            top,
            timeout,
            _path(common_state),
            max_interleave,
        )

    def plan(
        self,
        problem_or_state: Union[SourceLike, Sequence[Any]],
        tasks: Optional[Sequence[Any]] = None,
        all: Optional[int] = None,
        seed: Optional[int] = None,
        timeout: Optional[float] = None,
        *,
        name: Optional[str] = None,
        max_depth: Optional[int] = None,
        final_state: bool = False,
    ) -> Dict[str, Any]:
        """``htnc plan --format json``. Either a problem (a path or its text; ``name`` picks one
        of several), or a state (a list of facts ``[PRED, ARG, ...]``) with ``tasks`` (a list
        of ``[TASK, ARG, ...]``). ``all=N`` finds up to N plans; ``seed`` chooses among
        alternatives at random, reproducibly."""
        if tasks is None:
            problem = _source(problem_or_state, "problem", "<problem>")
        else:
            if isinstance(problem_or_state, (str, os.PathLike)) or isinstance(problem_or_state, Mapping):
                raise TypeError("with tasks=, the first argument is the state: a list of facts")
            facts = " ".join(_atom(f, f"fact {i}") for i, f in enumerate(problem_or_state))
            network = " ".join(_atom(t, f"task {i}") for i, t in enumerate(tasks))
            problem = ("<problem>", f"(defproblem python {self.name} ({facts}) ({network}))")
        return self._compiled.plan(problem, name, 1 if all is None else all, seed, timeout, max_depth, final_state)

    def causes(self) -> Dict[str, Any]:
        """``htnc compile --emit causes --format json``: the inverted table EXPLAIN uses."""
        return self._compiled.causes()

    def planner(self) -> Dict[str, Any]:
        """``htnc compile --emit planner --format json``: the forward decomposition table."""
        return self._compiled.planner()

    def imitate(
        self,
        demo: ObservationsLike,
        scene: SourceLike,
        demo_scene: Optional[SourceLike] = None,
        profile: Optional[SourceLike] = None,
        timeout: Optional[float] = None,
    ) -> Dict[str, Any]:
        """``htnc imitate --format json``: explain the demonstration, match its objects to the
        new scene's, and plan the intention there. The profile defaults, as in the CLI, to
        ``DOMAIN.scene.json`` beside a domain loaded from a path."""
        if profile is None and self._path is not None:
            beside = Path(self._path).with_suffix(".scene.json")
            profile = beside if beside.is_file() else None
        return self._compiled.imitate(
            _source(demo, "demo", "<demo>"),
            _source(scene, "scene", "<scene>"),
            None if demo_scene is None else _source(demo_scene, "demo_scene", "<demo scene>"),
            None if profile is None else _source(profile, "profile", "<profile>"),
            timeout,
        )

    def evaluate(
        self,
        corpus: Union[str, "os.PathLike[str]"],
        common_state: Union[str, "os.PathLike[str]", None] = None,
        limit: Optional[int] = None,
        skip: int = 0,
        timeout_per_session: Optional[float] = 1.0,
        jobs: int = 0,
    ) -> Dict[str, Any]:
        """``htnc eval --output``: explain every session of a plan corpus (JSON lines) and
        score it against its goal; the report as a dict."""
        return self._compiled.evaluate(os.fspath(corpus), _path(common_state), limit, skip, timeout_per_session, jobs)


def load(path_or_text: SourceLike, hooks: Optional[HooksLike] = None, *, name: Optional[str] = None) -> Domain:
    """Compiles a domain from a path or from its text (a string that opens with `(` or `;`, or
    holds a newline, is text). ``name`` names a text source (its extension picks the language:
    ``.hddl``, ``.lisp``/``.shop`` for SHOP2, else htnc's). ``hooks`` registers Python
    functions beside the built-in hooks: ``{"near": (fn, "test", 2)}``."""
    source = _source(path_or_text, "the domain", name or "<domain>.htn")
    from_text = isinstance(path_or_text, str) and _is_text(path_or_text)
    compiled, found = _htnc.compile(source[0], source[1], dict(hooks) if hooks else None)
    _warn(found)
    return Domain(compiled, None if from_text else source[0])


def _domain(domain: Union[Domain, SourceLike]) -> Domain:
    return domain if isinstance(domain, Domain) else load(domain)


def imitate(domain: Union[Domain, SourceLike], demo: ObservationsLike, scene: SourceLike, **options: Any) -> Dict[str, Any]:
    """:meth:`Domain.imitate` on a domain or a domain's path."""
    return _domain(domain).imitate(demo, scene, **options)


def evaluate(domain: Union[Domain, SourceLike], corpus: Union[str, "os.PathLike[str]"], **options: Any) -> Dict[str, Any]:
    """:meth:`Domain.evaluate` on a domain or a domain's path."""
    return _domain(domain).evaluate(corpus, **options)
