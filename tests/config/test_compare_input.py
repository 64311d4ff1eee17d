"""Compare files: every malformed one exits 2 with one line per problem naming its field
(the CLI in-process), all problems at once; and what a valid one parses into."""

from __future__ import annotations

from pathlib import Path

import pytest
from conftest import FIG09, SCENARIOS

from wbc_mujoco.cli import EXIT_BAD_INPUT, main
from wbc_mujoco.config.compare import load_compare
from wbc_mujoco.errors import ParameterError

BASE = f'base = "{FIG09}"\n'
WBC = '[controllers.wbc]\ntype = "force_wbc"\n'
MC = (
    "[robustness]\nruns = 3\nseed = 1\n[robustness.parameters]\n"
    '"spacecraft.appendages.left.kx_n_per_m" = { distribution = "uniform", relative = 0.3 }\n'
)

CONTEST = "[contest]\nmax_force_n = 40.0\n"

# (case id, file text, what the message must contain)
CASES: list[tuple[str, str, str]] = [
    ("no base", WBC, "base = None: must name the base scenario file"),
    ("base missing", 'base = "nowhere.toml"\n' + WBC, "base = 'nowhere.toml': no such scenario file"),
    ("unknown key", BASE + "horizon = 3\n" + WBC, "horizon = 3: unknown field; did you mean 'horizon_s'"),
    ("no controllers", BASE, "controllers = None: must be a table of [controllers.NAME] tables"),
    ("controller not a table", BASE + "controllers = 3\n", "controllers = 3: must be a table"),
    ("controller without type", BASE + "[controllers.wbc]\nk0x_n_per_m = 5.0\n", "controllers.wbc = "),
    ("unknown type", BASE + '[controllers.x]\ntype = "pid"\n', "controllers.x.type = 'pid': must be one of force_wbc"),
    (
        "bad field value",
        BASE + '[controllers.pd]\ntype = "rigid_pd"\nnatural_frequency_rad_s = -1.0\n',
        "controllers.pd.natural_frequency_rad_s = -1.0: must be a finite number > 0",
    ),
    (
        "unknown field of a controller",
        BASE + '[controllers.pd]\ntype = "rigid_pd"\nnotch = true\n',
        "controllers.pd.notch = True: unknown field",
    ),
    (
        "bad choice",
        BASE + '[controllers.pd]\ntype = "rigid_pd"\nfilter = "bandpass"\n',
        "controllers.pd.filter = 'bandpass': must be one of none, notch, low_pass",
    ),
    ("bad name", BASE + '[controllers."2nd"]\ntype = "force_wbc"\n', "controllers.2nd = '2nd': a name of letters"),
    ("horizon too short", BASE + "horizon_s = 1.5\n" + WBC, "horizon_s = 1.5: must be longer than the reference"),
    ("bound from nobody", BASE + 'bound_from = "lqr"\n' + WBC, "bound_from = 'lqr': must name one of the controllers"),
    ("runs zero", BASE + WBC + MC.replace("runs = 3", "runs = 0"), "robustness.runs = 0: must be an integer"),
    ("seed missing", BASE + WBC + MC.replace("seed = 1\n", ""), "robustness.seed = None: must be given"),
    (
        "controller parameter dispersed",
        BASE + WBC + MC.replace("spacecraft.appendages.left.kx_n_per_m", "controller.k0x_n_per_m"),
        "robustness.parameters.controller.k0x_n_per_m",
    ),
    (
        "relative too large",
        BASE + WBC + MC.replace("relative = 0.3", "relative = 1.5"),
        "relative = 1.5: must be < 1 for a uniform spread",
    ),
    ("title not a string", BASE + "title = 3\n" + WBC, "title = 3: must be a string"),
    ("contest not a table", BASE + "contest = 3\n" + WBC, "contest = 3: must be a table of max_force_n"),
    ("contest unknown field", BASE + WBC + CONTEST + "max_force = 3\n", "contest.max_force = 3: unknown field"),
    (
        "contest force not positive",
        BASE + WBC + CONTEST.replace("40.0", "-1.0"),
        "contest.max_force_n = -1.0: must be a finite number > 0",
    ),
    (
        "contest force mode",
        BASE + WBC + CONTEST + 'force_mode = "diagonal"\n',
        "contest.force_mode = 'diagonal': must be one of axis, norm",
    ),
    ("contest without limits on ideal motors", BASE + WBC + "[contest]\n", "contest.max_force_n = None: must be given"),
    (
        "contest on a controller with no loop gains",
        BASE + WBC + '[controllers.lqr]\ntype = "lqr_oracle"\n' + CONTEST,
        "controllers.lqr.type = 'lqr_oracle': a contest tunes each controller's loop gains: one of force_wbc, rigid_pd",
    ),
    (
        "contest on the chain",
        f'base = "{SCENARIOS / "fig05_force_wbc_k0_50.toml"}"\n' + WBC + CONTEST,
        "contest = '(table)': kind = \"chain\" has no actuator limits to share",
    ),
    (
        "contest over thrusters",
        f'base = "{SCENARIOS / "fig09_thrusters.toml"}"\n' + WBC + CONTEST,
        "contest.max_force_n = 40.0: the base flies thrusters",
    ),
]


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "c.toml"
    path.write_text(text, encoding="utf-8")
    return path


@pytest.mark.parametrize(("text", "fragment"), [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_malformed_compare_file_exits_2_naming_the_field(tmp_path: Path, capsys, text: str, fragment: str) -> None:  # type: ignore[no-untyped-def]
    path = _write(tmp_path, text)
    assert main(["compare", str(path), "--no-progress"]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert fragment in err, err
    assert all(line.startswith(f"error: {path}: ") for line in err.splitlines()), err
    assert "Traceback" not in err


def test_every_problem_is_reported_at_once(tmp_path: Path) -> None:
    text = (
        BASE
        + "horizon = 3\nhorizon_s = 1.5\n"
        + '[controllers.pd]\ntype = "rigid_pd"\nnatural_frequency_rad_s = 0\nfilter = "x"\n'
        + '[controllers.q]\ntype = "nope"\n'
    )
    with pytest.raises(ParameterError) as info:
        load_compare(_write(tmp_path, text))
    fields = {p.field for p in info.value.problems}
    assert {
        "horizon",
        "horizon_s",
        "controllers.pd.natural_frequency_rad_s",
        "controllers.pd.filter",
        "controllers.q.type",
    } <= fields


def test_bad_output_paths_are_refused_before_running(tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    path = _write(tmp_path, BASE + WBC)
    assert main(["compare", str(path), "--plot", str(tmp_path / "f.jpg")]) == EXIT_BAD_INPUT
    assert "--plot" in capsys.readouterr().err
    assert main(["compare", str(path), "--json", str(tmp_path)]) == EXIT_BAD_INPUT
    assert "is a directory" in capsys.readouterr().err
    assert main(["compare", str(path), "--workers", "0"]) == EXIT_BAD_INPUT


def test_the_committed_compare_files_parse() -> None:
    """Every file under scenarios/compare/: each controller a spec of its kind, a seeded
    Monte Carlo drawn from the plant's own parameters, the WBC named for the bound."""
    files = sorted((SCENARIOS / "compare").glob("*.toml"))
    assert [f.stem for f in files] == [
        "chain",
        "fig09",
        "fig09_capture",
        "fig09_contest",
        "fig11",
        "fig14",
        "slew_3axis_3d",
        "slew_3axis_3d_thrusters",
    ]
    for f in files:
        spec = load_compare(f)
        assert spec.bound_from == "force_wbc" and spec.robustness is not None
        prefixes = ("spacecraft.", "spacecraft6.", "chain.", "actuators.")
        assert all(name.startswith(prefixes) for name in spec.robustness.names)
        again = load_compare(f)
        assert again.robustness is not None and again.robustness.values == spec.robustness.values  # the seed decides


def test_a_valid_file_parses_into_its_parts(tmp_path: Path) -> None:
    spec = load_compare(
        _write(tmp_path, BASE + "horizon_s = 5.0\n" + WBC + '[controllers.pd]\ntype = "rigid_pd"\n' + MC)
    )
    assert spec.names == ["wbc", "pd"] and spec.types == ("force_wbc", "rigid_pd") and spec.bound_from == "wbc"
    assert spec.base.horizon_s == 5.0 and spec.robustness is not None and spec.robustness.runs == 3
    run = spec.variant("pd", 1)
    kx = run.plant.appendage("left").kx_n_per_m
    assert kx != 7000.0 and abs(kx / 7000.0 - 1) <= 0.3  # drawn within +-30 %
    assert run.controller == dict(spec.controllers)["pd"]  # the same (nominal) spec on every plant


def test_a_contest_parses_into_limits_on_the_base(tmp_path: Path) -> None:
    """The contest's limits replace the base's motors (ideal there), for every controller,
    and the base's own thrusters are a contest's limits when it gives none."""
    from wbc_mujoco.studies.contest import limited

    spec = load_compare(_write(tmp_path, BASE + WBC + '[controllers.pd]\ntype = "rigid_pd"\n' + CONTEST))
    assert spec.contest is not None and spec.base.plant.actuators.saturation is None  # the untuned table's
    at = limited(spec)
    for name in spec.names:
        sat = at.scenario(name).plant.actuators.saturation
        assert sat is not None and sat.max_force_n == 40.0 and sat.max_torque_nm is None and sat.force_mode == "axis"
    jets = load_compare(_write(tmp_path, f'base = "{SCENARIOS / "fig09_thrusters.toml"}"\n' + WBC + "[contest]\n"))
    assert jets.contest is not None and jets.contest.as_dict(jets.base)["source"] == "base thrusters"
    assert limited(jets).base == jets.base
