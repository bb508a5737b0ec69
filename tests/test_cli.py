"""Command line (``heligym.cli.main``), run in-process; one subprocess run for ``python -m heligym``."""

from __future__ import annotations

import csv
import json
import math
import subprocess
import sys

from heligym.cli import main


def test_trim_table_json_csv(tmp_path, capsys):
    """Trim at 0 and 80 kt: table printed, JSON and CSV hold 2 rows of finite numbers."""
    js, cs = tmp_path / "trim.json", tmp_path / "trim.csv"
    assert main(["trim", "bo105", "--speed-kt", "0", "80", "--json", str(js), "--csv", str(cs)]) == 0
    out = capsys.readouterr().out
    assert "theta0" in out and "power_kW" in out
    rows = json.loads(js.read_text())
    assert [r["speed_kt"] for r in rows] == [0.0, 80.0]
    assert all(math.isfinite(v) for r in rows for v in r.values())
    with open(cs, newline="") as f:
        crow = list(csv.DictReader(f))
    assert len(crow) == 2
    assert all(math.isfinite(float(v)) for r in crow for v in r.values())
    assert float(crow[1]["theta0_deg"]) == rows[1]["theta0_deg"]


def test_trim_plot_png(tmp_path, capsys):
    """--plot writes a non-empty PNG."""
    png = tmp_path / "sweep.png"
    assert main(["trim", "bo105", "--speed-kt", "0", "40", "80", "--plot", str(png)]) == 0
    data = png.read_bytes()
    assert len(data) > 1000 and data[:8] == b"\x89PNG\r\n\x1a\n"


def test_linearize_prints_modes(tmp_path, capsys):
    """linearize prints A, B and the modes; JSON holds 8x8 A, 8x4 B and complex as [re, im]."""
    js, cs = tmp_path / "lin.json", tmp_path / "modes.csv"
    assert main(["linearize", "bo105", "--json", str(js), "--csv", str(cs)]) == 0
    out = capsys.readouterr().out
    assert "roll subsidence" in out and "theta0T" in out
    d = json.loads(js.read_text())
    assert len(d["A"]) == 8 and all(len(r) == 8 for r in d["A"])
    assert len(d["B"]) == 8 and all(len(r) == 4 for r in d["B"])
    assert d["state_names"] == ["u", "w", "q", "theta", "v", "p", "phi", "r"]
    assert all(len(m["eigenvalue"]) == 2 for m in d["modes"])
    assert "roll subsidence" in cs.read_text()


def test_unknown_aircraft(capsys):
    """An unknown aircraft returns 2 with a one-line message naming it, no traceback."""
    assert main(["trim", "no_such_heli", "--speed-kt", "0"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("heligym: error:") and "no_such_heli" in err
    assert "Traceback" not in err


def test_bad_number_and_usage(capsys):
    """A rejected value and a usage error both return 2."""
    assert main(["trim", "bo105", "--speed-kt", "-5"]) == 2
    assert "speed_kt" in capsys.readouterr().err
    assert main(["trim", "bo105"]) == 2
    assert "--speed-kt" in capsys.readouterr().err


def test_python_m_heligym_aircraft():
    """``python -m heligym aircraft`` lists the bundled aircraft and exits 0."""
    p = subprocess.run([sys.executable, "-m", "heligym", "aircraft"], capture_output=True, text=True,
                       timeout=60)
    assert p.returncode == 0, p.stderr
    assert "bo105" in p.stdout and "uh60a" in p.stdout
