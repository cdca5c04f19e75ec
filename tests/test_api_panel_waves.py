"""``/v1/panel-runs`` with ``"problem": "waves"``: queued, run by a worker, its dataset, the
wave pattern; at zero and at forward speed."""

import csv
import io
import math

import numpy as np
import pytest

from app.schemas.panel_run import PanelRunOut, PanelWavesRequest
from app.services.panel_waves import (
    check_speed,
    check_wave_run,
    damping_warnings,
    pair_summary,
    run_frequencies,
    run_wave_problem,
)
from solver.constants import GRAVITY_M_S2, KNOT_M_S
from solver.panel.dataset import load_netcdf
from tests.test_api_panel_runs import KEYS, READ
from tests.test_batches import run_one_job


def waves_body(**changes):
    ship = {"name": "Barge", "hull": {"library": "wigley", "scale": 0.1}, "vcg_m": -0.4,
            "radii_of_gyration": {"roll_m": 0.35, "pitch_m": 2.5, "yaw_m": 2.5},
            "restrained_dofs": ["surge", "sway", "yaw"], "roll_damping_fraction": 0.1}
    body = {"problem": "waves", "ships": [ship], "headings_deg": [180.0, 135.0],
            "wavelength_over_length": [1.0, 2.0, 4.0],
            "mesh": {"panels_length": 12, "panels_girth": 3, "panels_per_wavelength": 6}}
    body.update(changes)
    return body


def test_wave_run_end_to_end(keyed_client):
    posted = keyed_client.post("/v1/panel-runs", json=waves_body(), headers=KEYS)
    assert posted.status_code == 202, posted.text
    job = posted.json()
    assert job["problem"] == "waves" and job["status"] == "queued"
    run_one_job(keyed_client)
    body = keyed_client.get(f"/v1/panel-runs/{job['id']}", headers=READ).json()
    assert body["status"] == "done", body
    result = body["result"]
    assert "netcdf_base64" not in result
    assert result["dataset_ref"] == f"/v1/panel-runs/{job['id']}/dataset.nc"
    assert result["pattern_s"] >= 0.0
    PanelRunOut.model_validate(body)  # every field documented (the models forbid extras)
    summary = result["summary"]
    assert summary["headings_deg"] == [180.0, 135.0]
    # deep water is solved as a depth D with tanh(k_min D) >= tanh 4 (solver.panel.problems)
    assert summary["wavelength_over_length"][0] == pytest.approx([4.0, 2.0, 1.0], rel=1e-3)
    heave = summary["rao"]["heave"]
    assert heave["free"] and not summary["rao"]["surge"]["free"]
    # the longest wave (lambda = 4 L): the ship follows the surface, heave RAO near 1
    assert 0.8 < heave["amplitude_m_per_m"][0][0] < 1.2
    assert summary["rao"]["surge"]["amplitude_m_per_m"][0] == [0.0, 0.0, 0.0]
    dataset = keyed_client.get(result["dataset_ref"], headers=READ)
    assert dataset.status_code == 200 and dataset.content[:3] == b"CDF"
    ds = load_netcdf(dataset.content)
    assert ds["added_mass"].shape == (3, 6, 6)
    assert abs(ds["RAO"].sel(radiating_dof="heave").values[0, 0]) == pytest.approx(
        heave["amplitude_m_per_m"][0][0], rel=1e-6)
    table = list(csv.DictReader(io.StringIO(keyed_client.get(
        f"/v1/panel-runs/{job['id']}?format=csv", headers=READ).text)))
    assert len(table) == 6 and math.isclose(float(table[0]["heave_amplitude_m_per_m"]),
                                            heave["amplitude_m_per_m"][0][0], rel_tol=1e-9)
    plot = keyed_client.get(f"/v1/panel-runs/{job['id']}/plot.png", headers=READ)
    assert plot.status_code == 200 and plot.content[:4] == b"\x89PNG"
    # zero speed: the frequencies are met as they are, the control surface sees plain waves
    assert result["speed_kn"] == 0.0 and result["radiation_condition"] == "eigenfunction"
    assert result["encounter_omega_rad_s"] == [summary["omega_rad_s"]] * 2
    assert result["tau"] == [[0.0] * 3] * 2
    ring = result["control_surface"]
    assert len(ring) == 3 and all(all(c["reached"]) and c["critical_angle_deg"] is None
                                  for c in ring)
    assert ring[0]["k_s_rad_m"][0] == pytest.approx(2 * math.pi / 40.0, rel=2e-3)
    # ... and the wave pattern is kept and drawn too
    fields = result["wave_pattern"]["fields"]
    assert len(fields) == 2 and len(fields[0]) == 3 and fields[1][2]["shape"] == [61, 61]
    waves = keyed_client.get(f"/v1/panel-runs/{job['id']}/waves.png?heading_deg=135&index=2",
                             headers=READ)
    assert waves.status_code == 200 and waves.content[:4] == b"\x89PNG"
    for query, field in (("index=3", "index"), ("index=-1", "index"),
                         ("heading_deg=90", "heading_deg")):
        bad = keyed_client.get(f"/v1/panel-runs/{job['id']}/waves.png?{query}", headers=READ)
        assert bad.status_code == 422 and bad.json()["detail"][0]["field"] == field, bad.text


@pytest.mark.parametrize(("changes", "field", "words"), [
    ({"wavelength_over_length": None}, "", "either frequencies_rad_s"),
    ({"frequencies_rad_s": [1.0]}, "", "either frequencies_rad_s"),
    ({"speed_kn": 5.0, "headings_deg": [180.0, 45.0]}, "headings_deg[1]", "following"),
    ({"speed_kn": 5.0, "radiation_condition": "eigenfunction"}, "radiation_condition",
     "zero speed only"),
    ({"speed_kn": 8.0, "depth_m": 2.0}, "speed_kn", "Froude number"),
    ({"depth_m": 0.5}, "depth_m", "aground"),
    ({"ships": [{"hull": {"library": "wigley", "scale": 0.1}, "vcg_m": 0.0}]},
     "ships[0].vcg_m", "unstable in roll"),
    ({"ships": []}, "ships", ""),
    ({"mesh": {"panels_length": 200, "panels_girth": 40, "panels_per_wavelength": 20}},
     "mesh", "GiB"),
])
def test_wave_run_refused_at_submission(keyed_client, changes, field, words):
    answer = keyed_client.post("/v1/panel-runs", json=waves_body(**changes), headers=KEYS)
    assert answer.status_code == 422, answer.text
    detail = answer.json()["detail"][0]
    assert detail["field"].startswith(field) and words in detail["reason"]


def test_two_ships_need_a_separation_and_must_not_overlap(keyed_client):
    two = waves_body()
    two["ships"] = [two["ships"][0], {**two["ships"][0], "name": "Other"}]
    answer = keyed_client.post("/v1/panel-runs", json=two, headers=KEYS)
    assert answer.status_code == 422 and "separation_m" in answer.json()["detail"][0]["reason"]
    answer = keyed_client.post("/v1/panel-runs", json={**two, "separation_m": 0.5}, headers=KEYS)
    assert answer.status_code == 422
    assert answer.json()["detail"][0]["field"] == "separation_m"


def _field(values) -> np.ndarray:
    return np.array([[np.nan if v is None else v for v in row] for row in values], dtype=float)


def test_forward_speed_wave_run_end_to_end(keyed_client):
    # 3 kn in head seas: lambda/L 4 is met at tau < 1/4, lambda/L 2 at tau > 1/4
    # (the free surface meshed for the ring waves only, to keep the run short: the Kelvin-wave
    # rule is the solver's, tests/test_panel_forward.py)
    posted = keyed_client.post("/v1/panel-runs", json=waves_body(
        speed_kn=3.0, headings_deg=[180.0], wavelength_over_length=[2.0, 4.0],
        mesh={"panels_length": 12, "panels_girth": 3, "panels_per_wavelength": 6,
              "kelvin_panels": 0}), headers=KEYS)
    assert posted.status_code == 202, posted.text
    job = posted.json()
    run_one_job(keyed_client)
    body = keyed_client.get(f"/v1/panel-runs/{job['id']}", headers=READ).json()
    assert body["status"] == "done", body
    result = body["result"]
    speed = 3.0 * KNOT_M_S
    assert result["speed_kn"] == 3.0 and result["speed_m_s"] == pytest.approx(speed)
    assert result["radiation_condition"] == "doppler"
    summary = result["summary"]
    omega0 = np.array(summary["omega_rad_s"])               # the wave frequencies asked for
    k = 2 * math.pi / (np.array([4.0, 2.0]) * 10.0)
    assert omega0 == pytest.approx(np.sqrt(GRAVITY_M_S2 * k), rel=1e-7)
    # head seas, deep water: omega_e = omega_0 + k U with k = omega_0^2 / g
    encounter = omega0 + omega0 ** 2 / GRAVITY_M_S2 * speed
    assert result["encounter_omega_rad_s"][0] == pytest.approx(encounter, rel=1e-7)
    assert summary["encounter_omega_rad_s"] == result["encounter_omega_rad_s"]
    assert summary["solved_omega_rad_s"] == pytest.approx(encounter, rel=1e-7)
    tau = speed * encounter / GRAVITY_M_S2
    assert result["tau"][0] == pytest.approx(tau, rel=1e-5)
    assert tau[0] < 0.25 < tau[1]
    # the control surface: the ring wave arrives everywhere below tau = 1/4; above, a sector
    # ahead is quiescent (S_c2), astern it arrives along the radial
    slow, fast = result["control_surface"]
    assert slow["omega_rad_s"] == pytest.approx(encounter[0], rel=1e-7)
    assert all(slow["reached"]) and slow["critical_angle_deg"] is None
    assert not all(fast["reached"]) and not fast["reached"][0] and fast["reached"][36]
    assert fast["k_s_rad_m"][0] == 0.0 and fast["k_s_rad_m"][36] > 0.0
    assert fast["angle_deg"][36] == 180.0 and fast["theta_deg"][36] == pytest.approx(0.0,
                                                                                   abs=1e-6)
    assert fast["critical_angle_deg"] == pytest.approx(
        math.degrees(math.acos(1 / (4 * tau[1]))), rel=1e-4)
    assert len(slow["k_s_rad_m"]) == len(slow["theta_deg"]) == 72
    # the long wave: the ship follows the surface
    assert 0.8 < summary["rao"]["heave"]["amplitude_m_per_m"][0][0] < 1.2
    # the wave pattern: null in the waterplane and beyond the control circle; the incident
    # wave dominates around this small hull
    field = result["wave_pattern"]["fields"][0][1]
    real, imag = _field(field["real"]), _field(field["imag"])
    assert (np.isnan(real) == np.isnan(imag)).all()
    zeta = real + 1j * imag
    assert zeta.shape == (61, 61) and np.isnan(zeta[30, 30]) and np.isnan(zeta[0, 0])
    assert 0.9 < np.nanmedian(np.abs(zeta)) < 1.1
    assert result["speed_pressure"] == "direct"
    # the pressure form: "direct" is the default (one run), "tuck" another run
    fast_body = waves_body(
        speed_kn=3.0, headings_deg=[180.0], wavelength_over_length=[2.0, 4.0],
        mesh={"panels_length": 12, "panels_girth": 3, "panels_per_wavelength": 6,
              "kelvin_panels": 0})
    again = keyed_client.post("/v1/panel-runs", json={**fast_body, "speed_pressure": "direct"},
                              headers=KEYS).json()
    assert again["id"] == job["id"] and again["cached"] is True
    tuck = keyed_client.post("/v1/panel-runs", json={**fast_body, "speed_pressure": "tuck"},
                             headers=KEYS).json()
    assert tuck["id"] != job["id"] and tuck["cached"] is False
    table = list(csv.DictReader(io.StringIO(keyed_client.get(
        f"/v1/panel-runs/{job['id']}?format=csv", headers=READ).text)))
    assert float(table[1]["encounter_omega_rad_s"]) == pytest.approx(encounter[1], rel=1e-7)
    for path in ("waves.png?index=1", "waves.svg?heading_deg=180", "plot.png"):
        image = keyed_client.get(f"/v1/panel-runs/{job['id']}/{path}", headers=READ)
        assert image.status_code == 200, image.text
        assert image.content[:4] == b"\x89PNG" or b"<svg" in image.content[:400]


def test_forward_speed_frequencies_pair_every_heading_with_its_encounter_frequency():
    request = PanelWavesRequest.model_validate(waves_body(
        speed_kn=6.0, headings_deg=[180.0, 90.0], wavelength_over_length=[2.0, 4.0]))
    freqs = run_frequencies(request, 10.0)
    speed = 6.0 * KNOT_M_S
    k = freqs.wave_omega ** 2 / GRAVITY_M_S2
    assert freqs.encounter[0] == pytest.approx(freqs.wave_omega + k * speed)   # head
    assert freqs.encounter[1] == pytest.approx(freqs.wave_omega)               # beam
    assert freqs.solved.size == 4 and (np.diff(freqs.solved) > 0).all()
    assert freqs.solved[freqs.index] == pytest.approx(freqs.encounter)
    # the summary of the solved grid [heading][solved] is re-indexed to [heading][wave]
    solved = freqs.solved.tolist()
    grid = [[10 * h + j for j in range(4)] for h in range(2)]
    summary = {"omega_rad_s": solved, "period_s": [1.0] * 4, "headings_deg": [180.0, 90.0],
               "wavelength_m": grid, "wavelength_over_length": None,
               "hydrodynamics": {"heave": {"added_mass_kg": [0, 1, 2, 3],
                                           "excitation_phase_deg": grid}},
               "rao": {"heave": {"body": "Barge", "free": True, "amplitude_m_per_m": grid,
                                 "phase_deg": grid}}}
    out = pair_summary(summary, freqs)
    assert out["solved_omega_rad_s"] == solved
    assert out["omega_rad_s"] == pytest.approx(freqs.wave_omega)
    index = freqs.index.tolist()
    assert out["rao"]["heave"]["amplitude_m_per_m"] == [[10 * h + j for j in index[h]]
                                                        for h in range(2)]
    assert out["hydrodynamics"]["heave"]["added_mass_kg"] == index
    assert out["rao"]["heave"]["free"] is True


def test_depth_froude_number_above_0_7_is_warned():
    request = PanelWavesRequest.model_validate(waves_body(speed_kn=7.0, depth_m=2.0))
    warnings = check_speed(request)          # U / sqrt(g h) = 0.81
    assert len(warnings) == 1 and "Froude number 0.81" in warnings[0]
    assert check_speed(PanelWavesRequest.model_validate(waves_body(speed_kn=7.0))) == []


def test_length_froude_number_above_0_25_is_warned():
    # the 10 m Wigley barge: 5 kn is Fn 0.26, 4 kn Fn 0.21 (the uniform-stream linearisation
    # overpredicts the heave/pitch resonance above Fn 0.25: tests/test_panel_forward.py)
    def warned(speed_kn):
        request = PanelWavesRequest.model_validate(waves_body(
            speed_kn=speed_kn, headings_deg=[180.0], wavelength_over_length=[2.0]))
        return [w for w in check_wave_run(request) if "uniform-stream" in w]
    assert len(warned(5.0)) == 1 and "Barge: Froude number 0.26" in warned(5.0)[0]
    assert warned(4.0) == []


def test_negative_damping_is_warned_once_per_mode():
    from types import SimpleNamespace
    damping = np.zeros((3, 2, 2))
    damping[:, 0, 0] = [100.0, -50.0, -0.01]          # the last: round-off of a zero
    damping[:, 1, 1] = [10.0, 20.0, 30.0]
    coefficients = SimpleNamespace(damping=damping, omega=np.array([1.0, 1.5, 2.0]),
                                   dofs=("Barge__surge", "Barge__heave"))
    warnings = damping_warnings(coefficients)
    assert len(warnings) == 1 and warnings[0].startswith("Barge__surge: negative damping (-50")
    assert "omega_e 1.5 rad/s" in warnings[0]
    damping[1, 0, 0] = 5.0
    assert damping_warnings(coefficients) == []


@pytest.mark.parametrize("given, solved", [(None, "direct"), ("tuck", "tuck")])
def test_the_pressure_form_reaches_the_solver(monkeypatch, given, solved):
    import solver.panel.problems as problems
    seen = {}

    class Stop(Exception):
        pass

    def capture(*args, **kwargs):
        seen.update(kwargs)
        raise Stop

    monkeypatch.setattr(problems, "solve_wave_problems", capture)
    body = waves_body(speed_kn=3.0, headings_deg=[180.0], wavelength_over_length=[2.0])
    if given:
        body["speed_pressure"] = given
    with pytest.raises(Stop):
        run_wave_problem({"request": body})
    assert seen["speed_pressure"] == solved and seen["speed_m_s"] == pytest.approx(
        3.0 * KNOT_M_S)


def test_a_free_surface_the_exact_plan_refuses_is_named_as_the_requests_mesh(monkeypatch):
    """The submission's estimate is a lower bound: what only the exact mesh plan refuses fails
    in the job, naming the request's field (``mesh``), not the solver's (``free_surface``)."""
    import solver.panel.problems as problems
    from solver.errors import InputError

    def refuse(*args, **kwargs):
        raise InputError("free_surface", "needs 9 GiB of dense matrices")

    monkeypatch.setattr(problems, "solve_wave_problems", refuse)
    body = waves_body(headings_deg=[180.0], wavelength_over_length=[2.0])
    with pytest.raises(InputError) as refused:
        run_wave_problem({"request": body})
    assert refused.value.field == "mesh" and "9 GiB" in refused.value.reason
