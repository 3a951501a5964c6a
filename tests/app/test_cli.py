"""The command line: analyze, config, reproduce."""

import json
from pathlib import Path

import pandas as pd
import pytest

from chutedyn.model.presets import TABLE3

KEYS = ["m_L", "R_L", "R_C", "W_tot", "q_inf", "L_L", "L_C", "b", "omega_n", "omega_d",
        "zeta", "period"]


@pytest.mark.parametrize("case", list(TABLE3))
def test_analyze_json_has_every_quantity_with_unit(cli, case):
    code, out, err = cli("analyze", "--case", case, "--format", "json")
    assert code == 0, err
    d = json.loads(out)
    for k in KEYS:
        assert set(d[k]) == {"value", "unit"}
    assert round(d["L_L"]["value"], 2) == TABLE3[case]["L_L"]
    assert d["L_L"]["unit"] == "ft" and d["omega_n"]["unit"] == "rad/s"
    assert d["regime"] in ("undamped", "growing", "damped")


def test_analyze_table(cli):
    code, out, _ = cli("analyze", "--case", "c", "--units", "si")
    assert code == 0
    assert "L_L" in out and " m " in out and "regime: undamped" in out


def test_analyze_statically_divergent_json_is_valid(cli, tmp_path):
    code, text, _ = cli("config", "--case", "a")
    p = tmp_path / "div.toml"
    p.write_text(text.replace('"0.85 1/rad"', '"-2 1/rad"'))
    code, out, _ = cli("analyze", p, "--format", "json")
    d = json.loads(out)  # strict JSON: no NaN or Infinity
    assert d["regime"] == "statically divergent" and d["period"]["value"] is None


@pytest.mark.slow
def test_reproduce_writes_everything(cli, tmp_path):
    out = tmp_path / "rep"
    code, stdout, err = cli("reproduce", "--out", out)
    assert code == 0, err
    df = pd.read_csv(out / "table3.csv")
    assert list(df["L_L [ft]"]) == [TABLE3[c]["L_L"] for c in TABLE3]
    for n in range(4, 13):
        assert (out / f"fig{n:02d}.png").stat().st_size > 10_000
    md = (out / "report.md").read_text()
    for n in range(4, 13):
        assert f"fig{n:02d}.png" in md
    assert "<img" in (out / "report.html").read_text()
    lines = stdout.splitlines()
    verdicts = [line for line in lines if line.startswith("Fig.")]
    assert len(verdicts) == 10
    # every claim of Sec. IV.A and of Fig. 12 holds; of Fig. 11's two claims, the
    # amplitude trend holds and the dumbbell-multibody agreement fails in case b (report)
    assert all(" - shown; see " in v for v in verdicts if not v.startswith("Fig. 11"))
    assert sum("not shown: " in v for v in verdicts) == 1
    assert all(f'id="fig-{v.split()[1][:-1]}"' in md for v in verdicts)
    assert "10 claims of the paper: 9 shown, 1 not shown" in stdout
    wrote = [line.removeprefix("wrote ") for line in lines if line.startswith("wrote ")]
    assert len(wrote) == 2 + 9 + 2 and all(Path(w).is_file() for w in wrote)
    assert err == ""  # progress only on a terminal


def test_reproduce_rejects_bad_span(cli, tmp_path):
    code, _, err = cli("reproduce", "--out", tmp_path, "--t-end", "-1")
    assert code == 2 and "--t-end" in err
