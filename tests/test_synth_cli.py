"""``hybridsim synth ...`` through hybridsim.cli.main: exit codes, files, clear errors."""
import json
from pathlib import Path

import pytest
import yaml

from hybridsim.cli import main

SYNTH = Path(__file__).resolve().parents[1] / "runtapes" / "synth"


def test_gains_command_writes_coefficient_tables(tmp_path, capsys):
    assert main(["synth", "gains", str(SYNTH / "reentry_gains.yaml"), "--out", str(tmp_path)]) == 0
    doc = yaml.safe_load((tmp_path / "reentry_gains_gains.yaml").read_text())
    assert doc["kind"] == "coefficient_tables"
    assert {"K_alpha", "K_q", "K_alpha_aps", "K_p_a", "K_r_r_aps"} <= set(doc["columns"])
    assert len(doc["columns"]["K_alpha"]) == len(doc["time"]) == 17
    assert (tmp_path / "reentry_gains_gains.csv").read_text().startswith("t,K_alpha,K_q,")
    assert (tmp_path / "reentry_gains_gains.png").stat().st_size > 1000
    assert "closed-loop eigenvalue check" in capsys.readouterr().out


def test_outfb_command(tmp_path):
    assert main(["synth", "outfb", str(SYNTH / "sling_load_outfb.yaml"), "--out", str(tmp_path),
                 "--quiet"]) == 0
    doc = json.loads((tmp_path / "sling_load_outfb_outfb.json").read_text())
    assert doc["converged"] and doc["gradient_norm"] < 1e-4
    J = doc["J_history"]
    assert all(b < a for a, b in zip(J, J[1:]))
    assert max(doc["closed_loop_eigenvalues"]["real"]) < 0


def test_outfb_grid_command(tmp_path):
    src = yaml.safe_load((SYNTH / "sling_load_outfb.yaml").read_text())
    src["grid"]["axes"] = [{"name": "q", "output": "theta_P", "values": [8.2, 32.8]}]
    src["grid"]["run"]["t_end"] = 30.0
    src["grid"]["run"].pop("authority")
    src["armijo"]["eps"] = 1e-3
    src.pop("output")
    f = tmp_path / "grid.yaml"
    f.write_text(yaml.safe_dump(src))
    assert main(["synth", "outfb-grid", str(f), "--out", str(tmp_path), "--quiet"]) == 0
    doc = json.loads((tmp_path / "grid_grid.json").read_text())
    scores = [p["score_eq56"] for p in doc["points"]]
    assert len(scores) == 2 and doc["best"]["score_eq56"] == min(scores)


def test_outfb_grid_rejects_controllers_beyond_the_authority(tmp_path):
    """The example's authority (3 cm): a controller asking more is rejected, the best stays within."""
    src = yaml.safe_load((SYNTH / "sling_load_outfb.yaml").read_text())
    src["grid"]["axes"] = [{"name": "r", "input": "delta_b", "values": [0.25, 100.0]}]
    src["grid"]["run"]["t_end"] = 30.0
    src["armijo"]["eps"] = 1e-3
    src.pop("output")
    f = tmp_path / "grid.yaml"
    f.write_text(yaml.safe_dump(src))
    assert main(["synth", "outfb-grid", str(f), "--out", str(tmp_path), "--quiet"]) == 0
    doc = json.loads((tmp_path / "grid_grid.json").read_text())
    low, high = doc["points"]
    assert not low["feasible"] and low["peaks"]["delta_b"] > 3.0
    assert high["feasible"] and high["peaks"]["delta_b"] < 3.0
    assert doc["best"]["weights"]["r"] == 100.0


def test_phaseplane_command(tmp_path):
    assert main(["synth", "phaseplane", str(SYNTH / "pitch_jets_phaseplane.yaml"),
                 "--out", str(tmp_path), "--quiet"]) == 0
    doc = json.loads((tmp_path / "pitch_jets_phaseplane_phaseplane.json").read_text())
    runs = doc["runs"]
    raw, comp = runs["delay 0.14 s, uncompensated"], runs["delay 0.14 s, compensated"]
    assert raw["limit_cycle"] and not comp["limit_cycle"]
    assert comp["impulse_rad_s"] < raw["impulse_rad_s"]
    assert doc["minimum_time_s"] == pytest.approx(2 * (0.17453 / 0.005) ** 0.5, rel=1e-3)
    assert len(doc["patch_settings"]["dfg"]["x_MU"]) == 17
    assert (tmp_path / "pitch_jets_phaseplane_phaseplane.png").stat().st_size > 1000


def _bad(tmp_path, name, text):
    f = tmp_path / name
    f.write_text(text)
    return f


def test_bad_input_missing_key_exit_2(tmp_path, capsys):
    f = _bad(tmp_path, "pp.yaml", "kind: phase_plane\naccelerations: [0.01]\n")
    assert main(["synth", "phaseplane", str(f)]) == 2
    err = capsys.readouterr().err
    assert "pp.yaml" in err and "missing key 'initial'" in err and "Traceback" not in err


def test_bad_input_unstabilising_start_gain_exit_2(tmp_path, capsys):
    src = yaml.safe_load((SYNTH / "sling_load_outfb.yaml").read_text())
    src["K_y0"] = [[0.0, 0.0, 0.0, 0.0]]
    f = _bad(tmp_path, "unstable.yaml", yaml.safe_dump(src))
    assert main(["synth", "outfb", str(f), "--out", str(tmp_path)]) == 2
    assert "does not stabilise" in capsys.readouterr().err


def test_bad_input_table_cell_exit_2(tmp_path, capsys):
    (tmp_path / "c.csv").write_text("t,Z_alpha,Z_q,M_alpha,M_q,M_de\n0,-0.1,1,-2,-0.2,-3\n"
                                    "10,-0.1,1,oops,-0.2,-3\n")
    f = _bad(tmp_path, "g.yaml", "kind: gain_synthesis\ntable: c.csv\nlongitudinal:\n"
                                 "  requested: {zeta_sp: 0.7, omega_sp: 1.5}\n"
                                 "  effectors: {aero: {Z_delta: 0.0, M_delta: M_de}}\n")
    assert main(["synth", "gains", str(f), "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "c.csv" in err and "line 3" in err and "M_alpha" in err


def test_bad_input_unknown_column_names_line(tmp_path, capsys):
    f = _bad(tmp_path, "g.yaml", "kind: gain_synthesis\ntable: {t: [0, 1], Z_alpha: [-1, -1], "
                                 "Z_q: [1, 1], M_alpha: [-2, -2], M_q: [-1, -1]}\nlongitudinal:\n"
                                 "  requested: {zeta_sp: 0.7, omega_sp: 1.5}\n"
                                 "  effectors: {aero: {Z_delta: 0.0, M_delta: M_elevon}}\n")
    assert main(["synth", "gains", str(f), "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "line 5" in err and "unknown column 'M_elevon'" in err


@pytest.mark.parametrize("armijo, words", [
    ("{eps: 1.0e-4, polish: yes please}", ["'polish' is 'yes please'", "true or false"]),
    ("{eps: 1.0e-4, polish_from: .nan}", ["'polish_from' is nan"]),
    ("{eps: 1.0e-4, polish_from: 1.0e+9}", ["polish_from = 1000000000.0", "0 < polish_from < 1"]),
    ("{eps: 1.0e-4, max_newton: -1}", ["max_newton = -1"]),
    ("{eps: 1.0e-4, max_newton: many}", ["'max_newton' is 'many'"]),
])
def test_bad_polish_settings_exit_2(tmp_path, capsys, armijo, words):
    text = (SYNTH / "sling_load_outfb.yaml").read_text()
    old = "armijo: {step: 1.0, grow: 1.5, shrink: 0.5, eps: 1.0e-4, max_iter: 50000}"
    assert old in text
    f = _bad(tmp_path, "o.yaml", text.replace(old, f"armijo: {armijo}"))
    assert main(["synth", "outfb", str(f), "--out", str(tmp_path)]) == 2
    err = " ".join(capsys.readouterr().err.split())
    assert "o.yaml" in err and "Traceback" not in err, err
    for w in words:
        assert w in err, err


def test_outfb_reports_the_newton_polish(tmp_path, capsys):
    src = yaml.safe_load((SYNTH / "sling_load_outfb.yaml").read_text())
    src["armijo"]["eps"] = 1e-8
    f = _bad(tmp_path, "tight.yaml", yaml.safe_dump(src))
    assert main(["synth", "outfb", str(f), "--out", str(tmp_path), "--quiet"]) == 0
    doc = json.loads((tmp_path / "tight_outfb.json").read_text())
    assert doc["converged"] and doc["newton_steps"] >= 1 and doc["gradient_norm"] < 1e-8
    assert "Newton polish" in doc["reason"]


def test_outfb_and_outfb_grid_never_write_the_same_file(tmp_path):
    """With one 'output: {result: …}' both tools used to write it; the grid now goes beside."""
    src = yaml.safe_load((SYNTH / "sling_load_outfb.yaml").read_text())
    src["grid"]["axes"] = [{"name": "q", "output": "theta_P", "values": [8.2, 32.8]}]
    src["grid"]["run"]["t_end"] = 30.0
    src["grid"]["run"].pop("authority")           # about files, not actuator limits
    src["armijo"]["eps"] = 1e-3
    src["output"] = {"result": "res/design.json"}
    f = tmp_path / "design.yaml"
    f.write_text(yaml.safe_dump(src))
    assert main(["synth", "outfb", str(f), "--quiet"]) == 0
    first = (tmp_path / "res" / "design.json").read_text()
    assert main(["synth", "outfb-grid", str(f), "--quiet"]) == 0
    assert (tmp_path / "res" / "design.json").read_text() == first
    assert "points" in json.loads((tmp_path / "res" / "design_grid.json").read_text())
