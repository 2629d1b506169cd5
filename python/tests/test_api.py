"""The package's API answers what the CLI's JSON answers, reads every form of input, and
reports bad input as HtncError with the diagnostic's fields."""

import json
import subprocess
import tempfile
from pathlib import Path

import pytest

import htnc
from conftest import ROOT, corpora

CLI = ROOT / "target" / "release" / "htnc"


def cli_json(*args):
    """The CLI's JSON for the same call (the release binary `cargo test --release` builds)."""
    if not CLI.exists():
        pytest.skip(f"NOTICE: {CLI} is not built (run `cargo build --release`); the CLI comparison is skipped")
    out = subprocess.run([str(CLI), *map(str, args), "--format", "json"], capture_output=True, text=True, cwd=ROOT)
    return json.loads(out.stdout)


def test_explain_equals_the_cli_for_a_path_a_dict_and_a_json_string():
    toy = htnc.load(ROOT / "domains/toy.htn")
    obs = ROOT / "examples/toy-gmr.json"
    expected = cli_json("explain", "domains/toy.htn", obs, "--parsimony", "top-level")
    assert toy.explain(obs, parsimony="top-level") == expected
    assert toy.explain(str(obs), parsimony="top-level") == expected
    assert toy.explain(json.loads(obs.read_text()), parsimony="top-level") == expected
    assert toy.explain(obs.read_text(), parsimony="top-level") == expected
    assert expected["counts"]["top_level"] == 3


def test_explain_reads_s_expression_observations_and_bounds_the_covers_listed():
    blocks = htnc.load(str(ROOT / "domains/blocks.htn"))
    expected = cli_json("explain", "domains/blocks.htn", "examples/blocks-tower.obs")
    assert blocks.explain((ROOT / "examples/blocks-tower.obs").read_text()) == expected
    few = htnc.load(ROOT / "domains/toy.htn").explain(ROOT / "examples/toy-gmr.json", "top-level", max_covers=1)
    assert len(few["covers"]) == 1 and few["counts"]["top_level"] == 3


def test_plan_a_problem_file_and_a_state_with_tasks():
    blocks = htnc.load(ROOT / "domains/blocks.htn")
    expected = cli_json("plan", "domains/blocks.htn", "examples/blocks-problem.htn")
    assert blocks.plan(ROOT / "examples/blocks-problem.htn") == expected
    state = [["ontable", "a"], ["ontable", "b"], ["on", "c", "a"], ["handempty"]]
    mine = blocks.plan(state, tasks=[["move", "a", "b"], ["move", "c", "a"]])
    assert mine["plans"][0]["actions"] == expected["plans"][0]["actions"]
    several = blocks.plan(state, tasks=[["move", "a", "b"]], all=3)
    assert several == cli_json("plan", "domains/blocks.htn", _problem_file(state, "(move a b)"), "--all", "3")
    assert blocks.plan(state, tasks=[["move", "a", "b"]], seed=7)["status"] == "found"


def _problem_file(state, tasks):
    """The same problem as a file, for the CLI."""
    facts = " ".join("(" + " ".join(f) + ")" for f in state)
    path = Path(tempfile.mkdtemp()) / "p.htn"
    path.write_text(f"(defproblem python blocks ({facts}) ({tasks}))")
    return path


def test_plans_and_covers_of_any_depth_come_back_as_dicts():
    # 2,000 steps by right recursion: a tree 2,000 levels deep, 4,000 levels of JSON, past
    # the recursion limit that json.loads (and so this package, before) stops at.
    countdown = htnc.load(ROOT / "tests/cases/ok/countdown.htn")
    n = 2000
    plan = countdown.plan([], [["count", n]])["plans"][0]
    assert plan["actions"] == [["!tick", i] for i in range(n, 0, -1)]
    explanation = countdown.explain({"actions": plan["actions"]}, max_covers=1)
    assert explanation["counts"]["top_level"] == 1
    for tree in (plan["tree"], explanation["covers"][0]["roots"][0]["tree"]):
        depth = 0
        while tree["children"]:
            assert tree["task"] == ["count", n - depth] and tree["leaves"] == list(range(depth, n))
            tree, depth = tree["children"][1], depth + 1
        assert depth == n and tree["task"] == ["count", 0]


def test_counts_past_64_bits_are_exact_python_ints(tmp_path):
    domain = tmp_path / "pairs.htn"
    domain.write_text("(defdomain pairs ((:operator (!a) () () ()) (:method (p) () ((!a) (!a))) (:method (q) () ((!a) (!a)))))")
    obs = tmp_path / "obs.json"
    n = 300
    obs.write_text(json.dumps({"actions": [["!a"]] * n}))
    # Tilings of n actions by single actions and pairs, each pair either p or q.
    ending_in_pair, ending_in_single = [1], [0]
    for i in range(1, n + 1):
        pair = 2 * (ending_in_pair[i - 2] + ending_in_single[i - 2]) if i >= 2 else 0
        ending_in_single.append(ending_in_pair[i - 1])
        ending_in_pair.append(pair)
    explanation = htnc.load(domain).explain(obs, "top-level", max_covers=3)
    assert explanation["counts"]["top_level"] == ending_in_pair[n] + ending_in_single[n] > 2**128
    assert explanation == cli_json("explain", domain, obs, "--parsimony", "top-level", "--max-covers", "3")


def test_the_compiled_tables_equal_compile_emit():
    monroe = htnc.load(ROOT / "domains/monroe.htn")
    assert monroe.causes() == cli_json("compile", "domains/monroe.htn", "--emit", "causes")
    assert monroe.planner() == cli_json("compile", "domains/monroe.htn", "--emit", "planner")


def test_imitate_the_bundled_dock_demo():
    expected = cli_json("imitate", "domains/baxter.htn", "examples/dock-demo.json", "examples/dock-scene.json")
    assert htnc.imitate(ROOT / "domains/baxter.htn", ROOT / "examples/dock-demo.json", ROOT / "examples/dock-scene.json") == expected
    assert expected["status"] == "found"


def test_evaluate_a_slice_of_the_monroe_corpus():
    monroe = corpora() / "monroe"
    if not monroe.is_dir():
        pytest.skip(f"NOTICE: {monroe} is absent; the corpus evaluation is skipped")
    report = htnc.evaluate(
        ROOT / "domains/monroe.htn", monroe / "monroe-shop3.jsonl", common_state=monroe / "common-state.json", limit=20
    )
    assert report["sessions"] == 20 and report["completed"] == 20
    assert report["truth_in_top_level"]["count"] == 20


def test_a_diagnostic_raises_htnc_error_with_its_fields():
    with pytest.raises(htnc.HtncError) as e:
        htnc.load("(defdomain bad ((:method (p) () ((q)))))")
    err = e.value
    assert err.code == "htnc::check::unknown_task"
    assert err.message == "unknown task `q`"
    assert err.labels[0]["start"] == {"offset": 34, "line": 1, "column": 35}
    assert "no operator or method defines this" in err.rendered and str(err) == err.rendered
    assert err.diagnostics[0]["code"] == err.code


def test_bad_observations_name_the_step():
    toy = htnc.load(ROOT / "domains/toy.htn")
    with pytest.raises(htnc.HtncError) as e:
        toy.explain({"actions": [["!g"], ["!nope"]]})
    assert "nope" in e.value.message and e.value.labels


def test_a_warning_is_a_python_warning():
    # SHOP2 accepts a branch whose subtask nothing defines; htnc warns.
    with pytest.warns(htnc.HtncWarning) as caught:
        htnc.load("(defdomain w ((:operator (!a) () () ()) (:method (p) () ((q)))))", name="w.lisp")
    [w] = caught
    assert w.message.diagnostic["code"] == "htnc::check::undefined_task"


def test_bad_arguments_are_value_errors():
    toy = htnc.load(ROOT / "domains/toy.htn")
    with pytest.raises(ValueError, match="no parsimony criterion"):
        toy.explain(ROOT / "examples/toy-gmr.json", parsimony="fewest")
    with pytest.raises(ValueError, match="timeout"):
        toy.explain(ROOT / "examples/toy-gmr.json", timeout=-1)
    with pytest.raises(ValueError, match="cannot be written as a symbol"):
        toy.plan([], tasks=[["t", "two words"]])
    with pytest.raises(FileNotFoundError):
        htnc.load("no/such/domain.htn")


def test_a_timeout_answers_timed_out():
    toy = htnc.load(ROOT / "domains/toy.htn")
    long = {"actions": [[a] for a in ["!g", "!m", "!r"] * 200]}
    out = toy.explain(long, parsimony="top-level", timeout=0)
    assert out["status"] == "timed-out"


def test_recognize_equals_the_cli():
    blocks = htnc.load(ROOT / "domains/blocks.htn")
    expected = cli_json("recognize", "domains/blocks.htn", "examples/blocks-tower.json", "--top", "3")
    assert blocks.recognize(ROOT / "examples/blocks-tower.json", top=3) == expected
    assert expected["goals"]


def test_priors_weigh_most_probable_and_recognition():
    monroe = corpora() / "monroe"
    if not monroe.is_dir():
        pytest.skip(f"NOTICE: {monroe} is absent; priors from the corpus are skipped")
    priors = Path(tempfile.mkdtemp()) / "priors.json"
    common = monroe / "common-state.json"
    if not CLI.exists():
        pytest.skip(f"NOTICE: {CLI} is not built; `htnc priors` is needed to write a priors file")
    subprocess.run(
        [str(CLI), "priors", "domains/monroe.htn", str(monroe / "monroe-shop3.jsonl"), "--common-state", str(common),
         "--limit", "50", "-o", str(priors)],
        cwd=ROOT, check=True, capture_output=True,
    )
    session = json.loads((monroe / "monroe-shop3.jsonl").open().readline())
    obs = {"init": session["init"], "actions": session["actions"][:3]}
    obs_file = Path(tempfile.mkdtemp()) / "prefix.json"
    obs_file.write_text(json.dumps(obs))
    domain = htnc.load(ROOT / "domains/monroe.htn")
    mine = domain.recognize(obs, priors=priors, common_state=common, top=5)
    assert mine == cli_json(
        "recognize", "domains/monroe.htn", obs_file, "--priors", priors, "--common-state", common, "--top", "5"
    )
    with pytest.raises(ValueError, match="htnc priors"):
        domain.recognize(obs, priors={"format": "nope"}, common_state=common)
    whole = {"init": session["init"] + json.loads(common.read_text()), "actions": session["actions"]}
    whole_file = Path(tempfile.mkdtemp()) / "whole.json"
    whole_file.write_text(json.dumps(whole))
    explained = domain.explain(whole, parsimony="most-probable", priors=priors)
    assert explained == cli_json(
        "explain", "domains/monroe.htn", whole_file, "--parsimony", "most-probable", "--priors", priors
    )
    assert explained["covers"]
