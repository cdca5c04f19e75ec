"""``methods.motions = "panel"``: a UKC check whose wave allowance takes the RAOs of a finished
3-D wave run of the same ship (run once, check many times), end to end through the API."""

from __future__ import annotations

import numpy as np
import pytest

from app.schemas.ship import HullSpec
from app.services.hulls import build_hull
from app.services.panel_runs import wave_run_raos
from solver.panel.dataset import load_netcdf
from solver.seakeeping import MotionShip, SeaState, WaveComponent, keel_motion
from solver.seakeeping.raos import rao_table_from_dataset
from tests.test_api_panel_runs import KEYS, READ
from tests.test_batches import run_one_job

HULL = {"library": "wigley", "scale": 0.1}


def _wave_run(client) -> str:
    ship = {"name": "Model", "hull": HULL, "vcg_m": -0.2,
            "radii_of_gyration": {"roll_m": 0.35, "pitch_m": 2.5, "yaw_m": 2.5},
            "restrained_dofs": ["surge", "sway", "yaw"], "roll_damping_fraction": 0.1}
    body = {"problem": "waves", "ships": [ship], "headings_deg": [135.0, 180.0],
            "depth_m": 1.2, "wavelength_over_length": [0.5, 0.7, 1.0, 1.4, 2.0, 3.0, 5.0],
            "mesh": {"panels_length": 12, "panels_girth": 3, "panels_per_wavelength": 6}}
    posted = client.post("/v1/panel-runs", json=body, headers=KEYS)
    assert posted.status_code == 202, posted.text
    run_one_job(client)
    run = client.get(f"/v1/panel-runs/{posted.json()['id']}", headers=READ).json()
    assert run["status"] == "done", run
    return run["id"]


def _check(run_id: str | None, motions: str = "panel") -> dict:
    methods = {"motions": motions}
    if run_id is not None:
        methods["wave_run_id"] = run_id
    return {"ship": {"name": "Model", "hull": HULL, "speed_kn": 0.0, "heading_deg": 0.0,
                     "gm_m": 0.3},
            "water": {"depth_m": 1.2},
            "waves": {"significant_height_m": 0.05, "peak_period_s": 4.0,
                      "direction_deg": 0.0},
            "policy": {"net_ukc_m": 0.05},
            "methods": methods,
            "outputs": {"max_speed": False, "max_draft": False, "speed_table": False}}


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    from tests.conftest import make_client

    path = tmp_path_factory.mktemp("panel-ukc")
    client = make_client(f"sqlite:///{path / 'ukc.db'}", path,
                         api_keys="r-key:read,c-key:compute,a-key:admin,o-key:compute:other")
    return client, _wave_run(client)


def test_a_check_takes_the_wave_runs_raos(run):
    client, run_id = run
    posted = client.post("/v1/ukc-checks", json=_check(run_id), headers=KEYS)
    assert posted.status_code == 201, posted.text
    answer = posted.json()
    wave = answer["allowances"]["wave_motion"]
    assert wave["source"] == f"3-D panel wave run {run_id}" and wave["value_m"] > 0.0
    assert any(f"wave run {run_id}" in d for d in answer["defaults_used"])
    # the allowance is keel_motion with the run's own RAO table (built here independently)
    dataset = client.get(f"/v1/panel-runs/{run_id}/dataset.nc", headers=READ).content
    hull = build_hull(HullSpec.model_validate(HULL))
    table = rao_table_from_dataset(load_netcdf(dataset), x_offset_m=hull.submerged_midships_m)
    bow = next(p for p in answer["points"] if p["name"] == "bow")
    h = hull.hydrostatics
    ship = MotionShip(h.lpp_m, h.beam_m, h.draft_m, h.block_coefficient, 0.3)
    sea = SeaState((WaveComponent(0.05, 4.0, 0.0),), 1.2)
    motion = keel_motion(ship, sea, 0.0, 0.0, [bow["x_m"]], [bow["y_m"]], 1800.0, raos=table)
    assert bow["allowances"]["wave_motion"] == pytest.approx(float(motion.mpm_m[0]), rel=0.02)
    # same ship, same sea: the 3-D RAOs and the default strip theory agree within a factor
    strip = client.post("/v1/ukc-checks", json=_check(None, "fast"), headers=KEYS).json()
    strip_bow = next(p for p in strip["points"] if p["name"] == "bow")["allowances"]["wave_motion"]
    assert 0.5 < bow["allowances"]["wave_motion"] / strip_bow < 2.0


def test_the_table_keeps_the_runs_reference_point_and_headings(run):
    client, run_id = run
    dataset = load_netcdf(client.get(f"/v1/panel-runs/{run_id}/dataset.nc",
                                     headers=READ).content)
    hull = build_hull(HullSpec.model_validate(HULL))
    table = rao_table_from_dataset(dataset, x_offset_m=hull.submerged_midships_m)
    assert table.mirrored and list(table.beta_deg) == [135.0, 180.0]
    reference = dataset["reference_point"].values[0, 0] + hull.submerged_midships_m
    assert table.x_ref_m == pytest.approx(reference)
    assert table.x_ref_m == pytest.approx(hull.hydrostatics.lcb_m, abs=1e-9)
    heave = dataset["RAO"].sel(radiating_dof="heave").transpose("omega", "heading").values
    np.testing.assert_allclose(np.sort(np.abs(table.heave[:, 1])),
                               np.sort(np.abs(heave[:, list(dataset["wave_direction"].values)
                                                    .index(180.0)])))


@pytest.mark.parametrize(("run_id", "motions", "words"), [
    ("no-such-run", "panel", "no panel run"),
    (None, "panel", "wave_run_id"),
])
def test_a_bad_wave_run_is_a_422_naming_the_field(run, run_id, motions, words):
    client, _ = run
    answer = client.post("/v1/ukc-checks", json=_check(run_id, motions), headers=KEYS)
    assert answer.status_code == 422, answer.text
    assert words in answer.text


def test_another_tenants_wave_run_is_not_found(run):
    client, run_id = run
    answer = client.post("/v1/ukc-checks", json=_check(run_id), headers={"X-API-Key": "o-key"})
    assert answer.status_code == 422 and "no panel run" in answer.text
    assert answer.json()["detail"][0]["field"] == "methods.wave_run_id"


def test_a_wave_run_of_another_ship_is_refused(run):
    client, run_id = run
    body = _check(run_id)
    body["ship"]["hull"] = {"library": "wigley", "scale": 0.12}
    body["water"]["depth_m"] = 1.5
    answer = client.post("/v1/ukc-checks", json=body, headers=KEYS)
    assert answer.status_code == 422 and "another ship" in answer.text


def test_the_service_function_reads_only_the_tenants_runs(run):
    client, run_id = run
    hull = build_hull(HullSpec.model_validate(HULL))
    table, notes = wave_run_raos(client.app.state.engine, run_id, None, hull, 1.2)
    assert table.source.endswith(run_id) and notes
    with pytest.raises(Exception, match="no panel run"):
        wave_run_raos(client.app.state.engine, run_id, "other", hull, 1.2)


@pytest.mark.parametrize(("motions", "method"), [
    ("fast", "strip_theory"), ("strip_theory", "strip_theory"),
    ("closed_form", "closed_form"), ("dvk", "dvk")])
def test_every_motion_method_reaches_its_own_allowance(run, motions, method):
    client, _ = run
    answer = client.post("/v1/ukc-checks", json=_check(None, motions), headers=KEYS)
    assert answer.status_code in (200, 201), answer.text        # 200: cached by another test
    wave = answer.json()["allowances"]["wave_motion"]
    assert wave["method"].startswith(method) and wave["value_m"] > 0.0
