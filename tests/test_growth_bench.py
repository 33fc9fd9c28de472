"""The growth benchmark's own arithmetic (no timing): its generated patches have the sizes it
names, its table gives the ratio of the best and of the median runs, ``--rounds`` is checked."""
from __future__ import annotations

import importlib.util

import pytest

from conftest import ROOT


def _growth():
    spec = importlib.util.spec_from_file_location("growth_bench", ROOT / "benchmarks" / "growth.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_generated_patches_have_the_sizes_the_tables_name(tmp_path):
    from hybridsim.machine.patchboard import load_patchboard
    g = _growth()
    for family, size, n in (("ring", 100, 96), ("ring", 10, 6), ("ltv", 100, 120), ("ltv", 10, 8)):
        pb = tmp_path / f"{family}{size}.yaml"
        pb.write_text(g.FAMILIES[family](size), encoding="utf-8")
        assert len(load_patchboard(pb).components) == n, (family, size)


def test_ratio_column_is_best_over_best_and_median_over_median():
    g = _growth()
    rows = [{"family": "ring", "size": 100, "kind": k, "status": "measured", "components": 96,
             "compile_s": 1.0, "setup_s": 1.0, "ns_per_step": best, "ns_per_step_median": med,
             "ns_per_step_per_component": best / 96}
            for k, best, med in (("table", 600.0, 900.0), ("straight", 200.0, 250.0))]
    md = g.markdown(rows, "python benchmarks/growth.py --rounds 7", rounds=7)
    table_row = next(line for line in md.splitlines() if line.startswith("| ring | 96 | table |"))
    assert table_row.rstrip(" |").endswith("3.0× (3.6×)")
    assert "7 rounds" in md


@pytest.mark.parametrize("bad", ["0", "-3", "two"])
def test_rounds_must_be_a_positive_whole_number(bad, capsys):
    with pytest.raises(SystemExit) as e:
        _growth().main(["--rounds", bad])
    assert e.value.code == 2
    assert "--rounds" in capsys.readouterr().err
