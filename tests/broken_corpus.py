"""A corpus of broken inputs generated from the example files (issue 11).

Every example tape, patchboard, problem and synth input in the repository is the seed of
mutants: each key made missing, of the wrong type, NaN, inf, huge, negative or zero; the
whole file truncated, empty, binary, non-UTF-8, UTF-16, deeply nested or alias-bombed;
referenced CSVs missing or holding text/NaN; expressions attempting imports, attribute
access and lambdas; command-line numbers that mean nothing.  Because the corpus is made
from the example files at test time, a key someone adds to an example is covered at once.

A case is run in-process through :func:`hybridsim.cli.main` and sorted into one outcome
class:

``good``        exit 2 and one ``error:`` line that names the file (or the option);
``valid``       the mutant is a valid input (``may_pass``) and ran: exit 0, or 1 for a
                check that failed or a run that stopped, with its one-line result;
``other error`` exit 2 whose line does not name the file;
``traceback``   an exception escaped ``main``;
``hang``        still running after :data:`CASE_SECONDS` of CPU time (or six times as long
                waiting);
``exit 0``      a mutant that cannot be valid was accepted (exit 0 or 1).
"""
from __future__ import annotations

import contextlib
import copy
import functools
import io
import math
import os
import re
import shutil
import signal
import traceback
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

import yaml

from conftest import error_lines

ROOT = Path(__file__).resolve().parent.parent
#: The example trees copied into each case's directory (relative paths between them kept).
TREES = ("runtapes", "patchboards", "examples")
#: A case may use this many seconds of CPU time (the process's, all threads: what the case
#: costs, whatever else the machine runs); a case that waits without using the CPU (a read
#: that blocks) is stopped after WALL_FACTOR times as many seconds of wall-clock time.
CASE_SECONDS = 10
WALL_FACTOR = 6
#: The seed studies' example files: their mutants are big problems (a tape build with its
#: digital simulations, a three-axis optimisation, 30 000-line built tapes), so the test suite
#: runs one key case in :data:`STUDY_KEY_SAMPLE` of theirs and their whole-file and CSV cases
#: once per file; ``HYBRIDSIM_CORPUS=all`` runs every case of theirs as of the others.
STUDIES = ("runtapes/ascent/", "runtapes/reentry/", "runtapes/sling_load/", "patchboards/ascent/",
           "patchboards/reentry/", "patchboards/auto/", "runtapes/problems/built/reentry_ref_auto",
           "runtapes/problems/reentry_ref")
#: Runs in the corpus are cut to this many interrupts (the corpus is about input, not work).
MAX_INTERRUPTS = 8
SYNTH_TOOLS = {"gain_synthesis": "gains", "output_feedback": "outfb", "phase_plane": "phaseplane",
               "phase_plane_axes": "phaseplane", "trim": "trim-history"}
#: Runs of a sweep in the corpus (the example's 500 are work, not input).
SWEEP_RUNS = 20
EXPRESSION_KEYS = {"equations", "define", "integral", "expression", "index", "minimax", "terminal"}
ATTACKS = {
    "import": "__import__('os').system('true')",
    "attribute": "x.__class__.__bases__",
    "lambda": "(lambda: 1)()",
    "divide by zero": "1/0",
    "overflow": "10**400",
    "comprehension": "[a for a in ()]",
    "deep nesting": "(" * 300 + "1" + ")" * 300,
    "long": "+".join(["1"] * 20000),
    "unknown name": "nosuchname + 1",
}


@dataclass
class Case:
    """One broken input: how to make it in a copy of the example trees and how to run it."""

    name: str
    target: str                          # file the case is about (relative to the copy)
    argv: list[str]                      # '{root}' is replaced by the copy's directory
    make: Callable[[Path], None]         # change the copy
    may_pass: bool = False               # the mutant may be a valid input
    mentions: str | None = None          # what the error line must name (default: the file name)
    key_case: bool = False               # a mutation of one key (sampled in the suite)

    def __repr__(self) -> str:
        return self.name


@dataclass
class Outcome:
    cls: str
    code: int | None
    line: str
    seconds: float
    detail: str = ""


# ------------------------------------------------------------------ the example files
_FAST_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
_FAST_DUMPER = getattr(yaml, "CSafeDumper", yaml.SafeDumper)


@functools.lru_cache(maxsize=None)
def _plain(path: Path) -> Any:
    """The example file as plain data (shared: copy before changing it)."""
    return yaml.load(path.read_text(encoding="utf-8"), Loader=_FAST_LOADER)


def _command_for(rel: str, data: Any) -> list[str] | None:
    """The CLI command that reads the example file ``rel`` (None: not an input we run)."""
    f = "{root}/" + rel
    if rel.startswith("patchboards/"):
        return ["patch", f]
    if not isinstance(data, dict):
        return None
    kind = data.get("kind")
    if kind in SYNTH_TOOLS:
        return ["synth", SYNTH_TOOLS[kind], f, "--quiet", "--out", "{root}/out_synth"]
    if kind == "operating_point":       # trim, linearize and modes read it; linearize trims too
        return ["linearize", f, "--quiet", "--out", "{root}/out_lin"]
    if kind == "vehicle_data":
        return ["preprocess", f, "--quiet", "-o", "{root}/out_pre/coefficients.csv"]
    # a problem that 'extends' another takes over its run, which the corpus cuts short: its
    # dynamic check and its scales from the whole run no longer fit, so every mutant would be
    # refused for that; such files are left out
    if "problem" in data and "equations" in data:
        return ["tape", "build", f, "--quiet", "-o", "{root}/out_built/tape.yaml"]
    if "runtape" in data and "sweep" in data:
        return ["sweep", f, "--local", "--quiet", "--out", "{root}/out_sweep"]
    if "runtape" in data:
        if "optimize" in data:
            return ["optimize", f, "--quiet", "--out", "{root}/out_opt"]
        if data.get("static_check") or data.get("dynamic_check"):
            return ["check", f, "--out", "{root}/out_check"]
        return ["run", f, "--quiet", "--out", "{root}/out_run"]
    return None


@functools.lru_cache(maxsize=None)
def example_files() -> dict[str, list[str]]:
    """Every example YAML file (relative path) with the command that reads it."""
    out: dict[str, list[str]] = {}
    for tree in TREES:
        for p in sorted((ROOT / tree).rglob("*.yaml")):
            rel = p.relative_to(ROOT).as_posix()
            try:
                argv = _command_for(rel, _plain(p))
            except yaml.YAMLError:
                continue
            if argv:
                out[rel] = argv
    return out


def _number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) and v > 0


def _shorten(data: Any) -> Any:
    """The example with its run cut to a few interrupts and its searches made small (the
    corpus is about input, not work): ``run.length`` to :data:`MAX_INTERRUPTS` interrupts (a
    gain-schedule optimisation: at least one update interval, its look-ahead within the run),
    and what may not exceed the run with it (a dynamic check's length, the scaling's
    ``estimate_length``); grids to 3 points, gradient searches to 2 iterations."""
    if not isinstance(data, dict):
        return data
    run = data.get("run")
    opt = data.get("optimize") if isinstance(data.get("optimize"), dict) else {}
    if isinstance(run, dict) and _number(run.get("length")) and _number(run.get("interrupt")):
        keep = MAX_INTERRUPTS * run["interrupt"]
        update, lookahead = opt.get("update"), opt.get("lookahead")
        if opt.get("schedules") and _number(update):
            keep = max(keep, update)
            if _number(lookahead) and lookahead > keep:
                opt["lookahead"] = keep
        if run["length"] > keep:
            run["length"] = keep
            for section, key in (("dynamic_check", "length"), ("scaling", "estimate_length")):
                sec = data.get(section)
                if isinstance(sec, dict) and _number(sec.get(key)) and sec[key] > keep:
                    sec[key] = keep
    for group in ("parameters", "schedules"):
        for p in opt.get(group) or []:
            if isinstance(p, dict) and isinstance(p.get("grid"), int):
                p["grid"] = min(p["grid"], 3)
    sweep = data.get("sweep")
    if isinstance(sweep, dict) and isinstance(sweep.get("runs"), int):
        sweep["runs"] = min(sweep["runs"], SWEEP_RUNS)
    grad = opt.get("gradient")
    if isinstance(grad, dict) and isinstance(grad.get("max_iter"), int):
        grad["max_iter"] = min(grad["max_iter"], 2)
    return data


def _check_command(rel: str, argv: list[str], path: tuple) -> list[str]:
    """The command that reads the key at ``path``: a tape's check sections are read by
    ``hybridsim check`` (``optimize`` drops them and rebuilds the checks at the optimum)."""
    if argv[0] == "optimize" and path and path[0] in ("static_check", "dynamic_check"):
        return ["check", "{root}/" + rel, "--out", "{root}/out_check"]
    return argv


def _dump(data: Any) -> str:
    return yaml.dump(data, Dumper=_FAST_DUMPER, sort_keys=False, allow_unicode=True, width=10_000)


# ------------------------------------------------------------------ key mutations
def _walk(data: Any, path: tuple = ()) -> list[tuple]:
    """Paths to every value in ``data``: dict keys, and the first item of each list (plus
    the first item of each distinct ``type`` in a list of mappings)."""
    paths = []
    if isinstance(data, dict):
        for k, v in data.items():
            paths.append(path + (k,))
            paths.extend(_walk(v, path + (k,)))
    elif isinstance(data, list):
        seen = set()
        for i, v in enumerate(data):
            kind = v.get("type") if isinstance(v, dict) else type(v).__name__
            if not isinstance(kind, (str, int, float, bool, type(None))) or kind in seen:
                continue
            seen.add(kind)
            paths.append(path + (i,))
            paths.extend(_walk(v, path + (i,)))
    return paths


def _signature(argv: list[str], data: Any, path: tuple) -> str:
    """The key's place in its schema (list items by their ``type``), for de-duplication."""
    parts, node = [], data
    for p in path:
        if isinstance(p, int):
            kind = node[p].get("type") if isinstance(node[p], dict) else ""
            parts.append(f"[{kind}]")
        else:
            parts.append("*" if parts and parts[-1] in ID_MAPS else str(p))
        node = node[p]
    return ("patch:" if argv[0] == "patch" else "") + ".".join(parts)


#: Keys that document a file and are not read as input (the built tape's listings, notes).
INFORMATIONAL = {"description", "note", "title", "built_from", "source"}
#: Sections of a built run tape that record how it was built (the scaling's listing, the
#: pot listing, what the automatic patcher generated): written by ``tape build`` for people
#: and the HTML report, never read as input by run, check or optimize.  In a problem file
#: ``scaling:`` and ``autopatch:`` are input and are mutated.
BUILD_RECORDS = {"pot_listing", "scaling", "autopatch"}
#: Mappings whose keys are the user's names (pots, ICs, states …), not the schema's keys:
#: one of their entries stands for all in the de-duplication of cases.
ID_MAPS = {"pots", "ics", "params", "dacs", "states", "constants", "equations", "define", "maxima",
           "signals", "rates", "expected", "coefficients", "side_conditions", "effectors", "aero",
           "aps", "faults", "weights", "switchings"}


def _set(data: Any, path: tuple, value: Any, delete: bool = False) -> Any:
    data = copy.deepcopy(data)
    node = data
    for p in path[:-1]:
        node = node[p]
    if delete:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return data


def _get(data: Any, path: tuple) -> Any:
    for p in path:
        data = data[p]
    return data


def _mutations(value: Any, under_expression: bool) -> list[tuple[str, Any, bool]]:
    """(label, new value, may the result be valid) for one value."""
    out: list[tuple[str, Any, bool]] = []
    if isinstance(value, bool):
        out.append(("wrong type", "maybe", False))
    elif isinstance(value, (int, float)):
        out += [("wrong type", "abc", False), ("nan", float("nan"), False),
                ("inf", float("inf"), False),
                ("huge", 1e308, True), ("negative", -abs(value) if value else -1.0, True),
                ("zero", 0 if isinstance(value, int) else 0.0, True)]
    elif isinstance(value, str):
        out.append(("sequence for a string", ["a", "b"], False))
        if under_expression:
            out += [(f"expression {k}", v, k == "divide by zero" and False) for k, v in ATTACKS.items()]
    elif isinstance(value, list):
        out += [("scalar for a list", 7, False), ("empty list", [], True)]
    elif isinstance(value, dict):
        out += [("scalar for a mapping", 7, False), ("list for a mapping", [1, 2], False),
                ("empty mapping", {}, True)]
    return out


def _optional(key: Any) -> bool:
    """Keys whose absence is plausibly valid (defaults exist)."""
    return True


def _classic_first(item: tuple[str, list[str]]) -> tuple[bool, bool]:
    """The classic run tapes and patches first, then the other examples (a sweep spec), then
    the seed studies' files: a schema place they share is the first one's case."""
    return item[0].startswith(STUDIES), item[0].startswith("examples/")


def key_cases(seen: set[str]) -> list[Case]:
    cases: list[Case] = []
    # the classic examples first: a key's schema place shared with a study is then a classic
    # file's case (sampled one in six in the suite, not one in forty)
    for rel, argv in sorted(example_files().items(), key=_classic_first):
        base = _shorten(copy.deepcopy(_plain(ROOT / rel)))
        for path in _walk(base):
            if any(p in INFORMATIONAL for p in path) or (argv[0] != "tape" and path[0] in BUILD_RECORDS):
                continue
            value = _get(base, path)
            sig = _signature(argv, base, path)
            under_expr = any(str(p) in EXPRESSION_KEYS for p in path)
            case_argv = _check_command(rel, argv, path)
            muts = [] if isinstance(path[-1], int) else [("missing", None, True)]
            muts += _mutations(value, under_expr)
            for label, new, may_pass in muts:
                key = f"{sig}:{label}"
                if key in seen:
                    continue
                seen.add(key)
                where = ".".join(str(p) for p in path)
                cases.append(Case(f"{rel}:{where}:{label}", rel, case_argv,
                                  _mutant_writer(rel, base, path, new, label == "missing"),
                                  may_pass=may_pass, key_case=True))
    return cases


def _mutant_writer(rel: str, base: Any, path: tuple, new: Any, delete: bool) -> Callable[[Path], None]:
    """Writes the mutant when the case is prepared (making hundreds of copies of a large
    built tape up front would cost minutes for the cases a run does not sample)."""
    def make(root: Path) -> None:
        _writer(rel, _dump(_set(base, path, new, delete=delete)))(root)
    return make


def _writer(rel: str, text: str | bytes) -> Callable[[Path], None]:
    def make(root: Path) -> None:
        p = root / rel
        if p.is_symlink() or p.exists():
            p.unlink()
        if isinstance(text, bytes):
            p.write_bytes(text)
        else:
            p.write_text(text, encoding="utf-8")
    return make


# ------------------------------------------------------------------ whole-file corruptions
def _alias_bomb() -> str:
    lines = ['a0: &a0 ["lol","lol","lol","lol","lol","lol","lol","lol","lol"]']
    for i in range(1, 10):
        refs = ",".join([f"*a{i - 1}"] * 9)
        lines.append(f"a{i}: &a{i} [{refs}]")
    return "\n".join(lines) + "\n"


def _replace_with(kind: str) -> Callable[[Path, str], None]:
    def make(root: Path, rel: str) -> None:
        p = root / rel
        p.unlink()
        if kind == "fifo":
            os.mkfifo(p)
        elif kind == "directory":
            p.mkdir()
        elif kind == "dangling symlink":
            p.symlink_to(root / "no_such_target.yaml")
    return make


#: Whole-file variants tried on every file; the others once per command (one loader each).
LIGHT = {"truncated", "empty", "non-UTF-8"}


def file_cases() -> list[Case]:
    cases: list[Case] = []
    heavy_done: set[str] = set()
    # the heavier variants once per command, on a classic example (the studies' files last)
    for rel, argv in sorted(example_files().items(), key=_classic_first):
        command = " ".join(argv[:2]) if argv[0] == "synth" else argv[0]
        text = (ROOT / rel).read_text(encoding="utf-8")
        raw = text.encode("utf-8")
        variants: dict[str, str | bytes] = {
            "truncated": text[: len(text) // 2],
            "truncated mid-line": text[: max(1, len(text) // 3)] + "\x00",
            "empty": "",
            "only a comment": "# nothing here\n",
            "binary": bytes(range(256)) * 8,
            "non-UTF-8": raw + b"\nname2: caf\xe9\n",
            "UTF-16": text.encode("utf-16"),
            "top level a list": "- a\n- b\n",
            "top level a scalar": "42\n",
            "deeply nested": "a: " + "[" * 5000 + "]" * 5000 + "\n",
            "deep mappings": "".join(" " * i + f"k{i}:\n" for i in range(1500)) + " " * 1500 + "1\n",
            "alias bomb": _alias_bomb(),
            "yaml tag": "!!python/object/apply:os.system ['true']\n",
            "duplicate keys": text + "\n" + text.splitlines()[0] + "\n" if text.splitlines()[0].strip() and not text.startswith("#") else text + "\nname: a\nname: b\n",
            "huge file": b"# " + b"x" * (33 * 1024 * 1024) + b"\n",
        }
        for label, content in variants.items():
            if command in heavy_done and label not in LIGHT:
                continue
            cases.append(Case(f"{rel}:file {label}", rel, argv, _writer(rel, content)))
        for label in ("fifo", "directory", "dangling symlink") if command not in heavy_done else ():
            mk = _replace_with(label)
            cases.append(Case(f"{rel}:file is a {label}", rel, argv,
                              (lambda m, r: (lambda root: m(root, r)))(mk, rel)))
        heavy_done.add(command)
    return cases


# ------------------------------------------------------------------ CSVs
def _reads(data: Any, name: str) -> bool:
    """Whether the example's data name the file ``name`` outside its ``output:`` section (a
    design tool's output CSV is written, not read, by the file that names it there)."""
    if isinstance(data, dict):
        return any(_reads(v, name) for k, v in data.items() if k != "output" and k not in INFORMATIONAL)
    if isinstance(data, list):
        return any(_reads(v, name) for v in data)
    return isinstance(data, str) and name in data


def csv_cases() -> list[Case]:
    cases: list[Case] = []
    files = example_files()
    for csv_path in sorted((ROOT / "runtapes").rglob("*.csv")):
        rel = csv_path.relative_to(ROOT).as_posix()
        users = [(r, a) for r, a in files.items()
                 if Path(r).parent == Path(rel).parent and _reads(_plain(ROOT / r), csv_path.name)]
        if not users:
            continue
        user_rel, argv = users[0]
        if "dynamic_check" in (ROOT / user_rel).read_text(encoding="utf-8") and \
                csv_path.name in str((_plain(ROOT / user_rel) or {}).get("dynamic_check")):
            argv = _check_command(user_rel, argv, ("dynamic_check",))
        lines = [ln for ln in csv_path.read_text(encoding="utf-8").splitlines()
                 if ln.strip() and not ln.lstrip().startswith("#")]
        header, rows = lines[0], lines[1:]
        ncol = len(header.split(","))

        def cell(value: str) -> str:
            if not rows:
                return header + "\n"
            first = rows[0].split(",")
            first[-1] = value
            return "\n".join([header, ",".join(first)] + rows[1:]) + "\n"

        variants: dict[str, str | bytes | None] = {
            "missing": None,
            "empty": "",
            "header only": header + "\n",
            "text in a cell": cell("abc"),
            "NaN in a cell": cell("nan"),
            "inf in a cell": cell("inf"),
            "short row": "\n".join([header, ",".join(["0"] * max(1, ncol - 1))] + rows[1:]) + "\n",
            "binary": bytes(range(256)) * 4,
            "non-UTF-8": (header + "\n" + "\n".join(rows)).encode() + b"\n\xff\xfe,\xe9\n",
        }
        for label, content in variants.items():
            if content is None:
                make = (lambda r: (lambda root: (root / r).unlink()))(rel)
            else:
                make = _writer(rel, content)
            cases.append(Case(f"{rel}:csv {label}", rel, argv, make, mentions=csv_path.name))
        cases.append(Case(f"{rel}:csv is a fifo", rel, argv,
                          (lambda r: (lambda root: ((root / r).unlink(), os.mkfifo(root / r))))(rel),
                          mentions=csv_path.name))
    return cases


# ------------------------------------------------------------------ command-line numbers
def cli_cases() -> list[Case]:
    tape, problem = "{root}/runtapes/damped.yaml", "{root}/runtapes/problems/damped.yaml"
    built = "{root}/runtapes/problems/built/damped.yaml"
    nothing = lambda root: None  # noqa: E731
    specs = []
    for v in ("nan", "inf", "-inf", "-1", "0", "1e300", "abc"):
        specs.append((f"run --time-scale {v}", ["run", tape, "--quiet", "--out", "{root}/o", "--time-scale", v],
                      "--time-scale"))
        specs.append((f"tape build --time-scale {v}", ["tape", "build", problem, "--quiet", "-o",
                                                       "{root}/o/t.yaml", "--time-scale", v], "--time-scale"))
    for v in ("nan", "inf", "-5", "1e9", "abc"):
        specs.append((f"run --inject-slow {v}", ["run", tape, "--quiet", "--out", "{root}/o", "--paced",
                                                 "--inject-slow", v], "--inject-slow"))
    for v in ("0", "-1", "abc", "1e3"):
        specs.append((f"run --slow-every {v}", ["run", tape, "--quiet", "--out", "{root}/o", "--paced",
                                                "--inject-slow", "1", "--slow-every", v], "--slow-every"))
    for v in ("gain:v:1=abc", "gain:v:1=nan", "gain:v:1=inf", "gain", "gain:nosuch:1=2", "nosuch:v",
              "ic:v=nan", "pot:kx=inf", "gain:v:99=2", "::::", "gain:v:1=-", "pot:kx=2"):
        specs.append((f"check --fault {v}", ["check", built, "--out", "{root}/o", "--fault", v], "fault"))
    return [Case(name, "(command line)", argv, nothing, mentions=m) for name, argv, m in specs]


#: The test suite runs every whole-file, CSV and command-line case and one key case in
#: :data:`KEY_SAMPLE` (chosen by a stable hash of the case name, so the same every run).
KEY_SAMPLE = 6


@functools.lru_cache(maxsize=None)
def all_cases() -> list[Case]:
    seen: set[str] = set()
    return key_cases(seen) + file_cases() + csv_cases() + cli_cases()


STUDY_KEY_SAMPLE = 40
STUDY_FILE_SAMPLE = 5


def _sampled(case: Case) -> bool:
    import zlib
    if case.target.startswith(STUDIES):
        return zlib.crc32(case.name.encode()) % (STUDY_KEY_SAMPLE if case.key_case else STUDY_FILE_SAMPLE) == 0
    return not case.key_case or zlib.crc32(case.name.encode()) % KEY_SAMPLE == 0


def suite_cases() -> list[Case]:
    """The cases the test suite runs (``HYBRIDSIM_CORPUS=all`` in the environment: all)."""
    if os.environ.get("HYBRIDSIM_CORPUS") == "all":
        return list(all_cases())
    return [c for c in all_cases() if _sampled(c)]


# ------------------------------------------------------------------ running a case
class _Timeout(BaseException):
    pass


def _alarm(signum, frame):  # pragma: no cover - only on a hang
    raise _Timeout()


def make_base(base: Path) -> Path:
    """A copy of the example trees with their runs shortened (made once per session)."""
    for tree in TREES:
        shutil.copytree(ROOT / tree, base / tree, symlinks=True)
    for rel in example_files():
        data = _plain(ROOT / rel)
        short = _shorten(copy.deepcopy(data))
        if short != data:
            (base / rel).write_text(_dump(short), encoding="utf-8")
            _give_whole_run_scales(base, rel, data, short)
    return base


def _give_whole_run_scales(base: Path, rel: str, data: Any, short: Any) -> None:
    """A problem's scales may come from its whole run (a coefficient's largest magnitude, a
    signal's estimated peak): cut to a few interrupts it would scale differently (a pot above
    1).  Its hand-made patch in the copy is given, as ``scale:``, the scales its built tape
    lists from the whole run, so that the cut problem is scaled as the whole one."""
    run, cut = data.get("run"), short.get("run")
    if not ("equations" in data and isinstance(run, dict) and isinstance(cut, dict)
            and run.get("length") != cut.get("length") and data.get("patch", "manual") == "manual"
            and isinstance(data.get("tape"), str) and isinstance(data.get("patchboard"), str)):
        return
    here = (ROOT / rel).parent
    built, patch = (here / data["tape"]).resolve(), (here / data["patchboard"]).resolve()
    try:
        signals = _plain(built)["scaling"]["signals"]
        prel = patch.relative_to(ROOT).as_posix()
    except (OSError, KeyError, TypeError, ValueError):
        return
    board = copy.deepcopy(_plain(patch))
    for comp in board.get("components") or []:
        sig = signals.get(comp.get("id")) if isinstance(comp, dict) else None
        if isinstance(sig, dict) and "scale" not in comp and _number(sig.get("scale")) and \
                str(sig.get("from", "")).startswith(("estimated", "largest magnitude")):
            comp["scale"] = sig["scale"]
    (base / prel).write_text(_dump(board), encoding="utf-8")


def prepare(case: Case, root: Path, base: Path) -> None:
    """Copy ``base`` into ``root`` and apply the case."""
    for tree in TREES:     # hard links: a case replaces the files it changes, never writes into them
        shutil.copytree(base / tree, root / tree, symlinks=True, copy_function=os.link)
    case.make(root)


@contextlib.contextmanager
def quick_figures():
    """matplotlib's layout and PNG rendering replaced by a stub for the corpus: the cases are
    about reading input; drawing a valid mutant's strip chart would be most of their time.
    hybridsim's own plotting code and its whole-file writing still run."""
    from matplotlib.figure import Figure
    saved = Figure.savefig, Figure.tight_layout

    def savefig(self, fname, *a, **kw):
        with open(fname, "wb") as fh:
            fh.write(b"\x89PNG stub\n")
    Figure.savefig, Figure.tight_layout = savefig, lambda self, *a, **kw: None
    try:
        yield
    finally:
        Figure.savefig, Figure.tight_layout = saved


def run_case(case: Case, root: Path) -> Outcome:
    """Run ``case`` in-process in ``root``; classify the outcome."""
    import time
    from hybridsim.cli import main

    argv = [a.replace("{root}", str(root)) for a in case.argv]
    err, out = io.StringIO(), io.StringIO()
    limit = float(os.environ.get("HYBRIDSIM_CORPUS_SECONDS", CASE_SECONDS))
    old = signal.signal(signal.SIGALRM, _alarm)
    old_prof = signal.signal(signal.SIGPROF, _alarm)
    signal.setitimer(signal.ITIMER_PROF, limit)          # the case's CPU time (all its threads)
    signal.alarm(int(limit * WALL_FACTOR))               # a case blocked without using the CPU
    t0 = time.process_time()
    code: int | None
    detail = ""
    cwd = os.getcwd()
    try:
        os.chdir(root)
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out), quick_figures():
            try:
                code = main(argv)
            except SystemExit as exc:  # argparse
                code = exc.code if isinstance(exc.code, int) else 2
    except _Timeout:
        return Outcome("hang", None, "", time.process_time() - t0)
    except BaseException:  # noqa: BLE001 - a traceback is the outcome we look for
        detail = traceback.format_exc()
        return Outcome("traceback", None, detail.strip().splitlines()[-1], time.process_time() - t0, detail)
    finally:
        signal.setitimer(signal.ITIMER_PROF, 0)
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)
        signal.signal(signal.SIGPROF, old_prof)
        os.chdir(cwd)
    seconds = time.process_time() - t0
    text = err.getvalue()
    lines = [ln for ln in text.splitlines() if ln.strip()]
    errors = error_lines(text)
    line = errors[-1] if errors else (lines[-1] if lines else "")
    if "Traceback" in text:
        return Outcome("traceback", code, line, seconds, text)
    if code == 2:
        mention = case.mentions or Path(case.target).name
        joined = " ".join(text.split())
        if len(errors) == 1 and mention in joined:
            return Outcome("good", code, line, seconds, text)
        if len(errors) == 1 and case.may_pass:
            # a valid input a design tool cannot serve ("no real gain gives these roots"): its
            # one-line refusal is the documented outcome
            return Outcome("valid", code, line, seconds, text)
        return Outcome("other error", code, line, seconds, text)
    if code in (0, 1, 130):
        return Outcome("valid" if case.may_pass else "exit 0", code, line or out.getvalue()[-200:], seconds, text)
    return Outcome("other error", code, line, seconds, text)


# ------------------------------------------------------------------ the whole corpus, by hand
def _run_in_worker(args: tuple[int, str, str]) -> tuple[int, Outcome]:
    import tempfile
    i, base, scratch = args
    case = all_cases()[i]
    with tempfile.TemporaryDirectory(dir=scratch) as d:
        prepare(case, Path(d), Path(base))
        return i, run_case(case, Path(d))


def main(argv: list[str] | None = None) -> int:
    """``python tests/broken_corpus.py [--only PREFIX ...] [--jobs N] [--suite]``: run the corpus
    (every case, or the suite's sample), print the count in each outcome class and every case
    not ``good``/``valid``.  Exit 1 if any case is a traceback, hang, exit 0 or other error."""
    import argparse
    import collections
    import json
    import multiprocessing
    import tempfile
    import time

    ap = argparse.ArgumentParser(description=main.__doc__)
    ap.add_argument("--only", nargs="*", default=[], help="run only the cases about files under these prefixes")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--suite", action="store_true", help="the test suite's sample, not every case")
    ap.add_argument("--jsonl", help="write one line per case here")
    ap.add_argument("--refusals", action="store_true",
                    help="only the cases that must be refused (not the mutants that may be valid)")
    ap.add_argument("--skip", help="a --jsonl file of cases already run")
    a = ap.parse_args(argv)
    every = all_cases()
    chosen = {id(c) for c in (suite_cases() if a.suite else every)}
    done = set()
    if a.skip:
        done = {json.loads(ln)["case"] for ln in open(a.skip, encoding="utf-8") if ln.strip()}
    ids = [i for i, c in enumerate(every) if id(c) in chosen and (not a.only or c.target.startswith(tuple(a.only)))
           and not (a.refusals and c.may_pass) and c.name not in done]
    print(f"{len(ids)} cases of {len(every)}", flush=True)
    # the workers are forked before this process warms up: a process that has run numba's
    # OpenMP threading layer cannot fork a child that uses it (libgomp aborts the child, and
    # the pool would wait for its case for ever)
    ctx = multiprocessing.get_context("fork")
    with tempfile.TemporaryDirectory() as scratch, ctx.Pool(a.jobs) as pool:
        base = make_base(Path(scratch) / "base")
        warm = Path(scratch) / "warm"
        warm.mkdir()
        prepare(Case("warm-up", "", [], lambda r: None), warm, base)
        for rel, argv_ in example_files().items():
            if a.only and not rel.startswith(tuple(a.only)):
                continue
            o = run_case(Case("warm-up " + rel, rel, argv_, lambda r: None, may_pass=True), warm)
            print(f"warm-up {rel}: {o.cls} exit {o.code} in {o.seconds:.1f} s {o.line[:200]}", flush=True)
        counts: collections.Counter = collections.Counter()
        t0 = time.perf_counter()
        out = open(a.jsonl, "w") if a.jsonl else None
        for n, (i, o) in enumerate(pool.imap_unordered(
                _run_in_worker, [(i, str(base), scratch) for i in ids]), 1):
            counts[o.cls] += 1
            c = every[i]
            if out:
                out.write(json.dumps({"case": c.name, "class": o.cls, "code": o.code, "line": o.line,
                                      "seconds": round(o.seconds, 2)}) + "\n")
                out.flush()
            if o.cls not in ("good", "valid") or o.seconds > CASE_SECONDS / 2:
                print(f"{o.cls:12s} {o.seconds:5.1f} s  {c.name}: exit {o.code}: {o.line[:300]}", flush=True)
            if n % 100 == 0:
                print(f"... {n}/{len(ids)} in {time.perf_counter() - t0:.0f} s: {dict(counts)}", flush=True)
        print(f"{len(ids)} cases in {time.perf_counter() - t0:.0f} s: {dict(counts)}")
    return 1 if set(counts) - {"good", "valid"} else 0


if __name__ == "__main__":
    raise SystemExit(main())
