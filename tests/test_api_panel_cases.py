"""``/v1/panel-cases``: Yuan, Incecik & Day's (2014) two bundled model pairs and the panel-run
bodies that rerun them (no panel solve here: the produced bodies are validated and submitted, not
run)."""

import math

import pytest

from app.schemas.panel_case import PanelCaseListOut, PanelCaseRequestOut
from app.schemas.panel_run import PanelWavesRequest
from app.services.panel_cases import case_request, list_cases, wavelength_ratios
from solver.constants import GRAVITY_M_S2, KNOT_M_S
from solver.errors import InputError
from solver.panel.cases import wave_case
from tests.test_api_panel_runs import KEYS, READ

MODEL1, MODEL2 = "yuan_model1_supply_frigate", "yuan_model2_tanker_lng"


def test_list_has_both_cases(keyed_client):
    answer = keyed_client.get("/v1/panel-cases", headers=READ)
    assert answer.status_code == 200, answer.text
    cases = {c["name"]: c for c in PanelCaseListOut.model_validate(answer.json()).model_dump()
             ["cases"]}
    assert set(cases) == {MODEL1, MODEL2}
    one = cases[MODEL1]
    assert [s["hull"] for s in one["ships"]] == ["yuan_supply_ship", "yuan_frigate"]
    assert one["speed_m_s"] == 6.18 and one["speed_kn"] == pytest.approx(12.01, abs=0.005)
    assert one["froude_number"] == pytest.approx(6.18 / math.sqrt(GRAVITY_M_S2 * 180.0))
    assert one["transverse_distance_m"] == 52.702 and one["heading_deg"] == 180.0
    assert one["ships"][0]["lcg_m"] == pytest.approx(90.0 - 1.688)
    two = cases[MODEL2]
    assert two["transverse_distance_m"] == 1.25 and two["longitudinal_distance_m"] == 0.09
    assert two["density_kg_m3"] == 1000.0 and two["ships"][1]["setup_corrections"] is not None
    assert keyed_client.get("/v1/panel-cases").status_code == 401


def test_model1_request_matches_the_paper():
    body = case_request(MODEL1)
    PanelCaseRequestOut.model_validate(body)
    request = PanelWavesRequest.model_validate(body["request"])
    assert request.separation_m == 52.702 and request.headings_deg == [180.0]
    assert request.speed_kn * KNOT_M_S == pytest.approx(6.18, abs=1e-5)
    assert round(request.speed_kn, 2) == 12.01 and request.density_kg_m3 == 1025.0
    # Gs abreast (d_l = 0): the frigate's midships 1.688 + 3.284 m aft of the supply ship's
    assert request.longitudinal_offset_m == pytest.approx(-4.972)
    supply, frigate = request.ships
    assert (supply.hull.library, frigate.hull.library) == ("yuan_supply_ship", "yuan_frigate")
    assert supply.lcg_m == pytest.approx(88.312) and frigate.lcg_m == pytest.approx(64.284)
    assert (supply.vcg_m, frigate.vcg_m) == (3.925, 2.049)
    assert (supply.radii_of_gyration.roll_m, frigate.radii_of_gyration.pitch_m) == (8.047, 30.5)
    assert supply.restrained_dofs == frigate.restrained_dofs == ["surge", "sway", "yaw"]
    assert (supply.roll_damping_fraction, frigate.roll_damping_fraction) == (0.2, 0.6)
    ratios = request.wavelength_over_length
    assert ratios[0] == 0.5 and ratios[-1] == 2.5 and len(ratios) == 21 and 1.0 in ratios
    assert request.depth_m is None                                 # deep water


def test_model2_request_and_what_it_leaves_out():
    body = case_request(MODEL2)
    request = PanelWavesRequest.model_validate(body["request"])
    assert request.separation_m == 1.25 and request.density_kg_m3 == 1000.0
    assert request.speed_kn * KNOT_M_S == pytest.approx(0.912, abs=1e-5)
    assert body["froude_number"] == pytest.approx(0.15, abs=0.001)
    # Ship_a's G 0.09 m ahead of Ship_b's: their midships 6 mm apart
    assert request.longitudinal_offset_m == pytest.approx(0.006)
    tanker, lng = request.ships
    assert tanker.restrained_dofs == ["surge", "sway"] and tanker.vcg_m == -0.052
    assert tanker.roll_damping_fraction is None and lng.roll_damping_fraction is None
    assert {1.2, 1.3} <= set(request.wavelength_over_length)
    notes = " ".join(body["notes"])
    for words in ("set-up corrections of lng_carrier", "B44v = 2 x B44", "roll centre",
                  "+3.9 %", "free surface"):
        assert words in notes, words


def test_speed_and_wavelength_overrides():
    body = case_request(MODEL1, n_wavelengths=5, speed_kn=0.0)
    assert body["request"]["speed_kn"] == 0.0 and body["froude_number"] == 0.0
    assert body["request"]["wavelength_over_length"] == [0.5, 1.0, 1.5, 2.0, 2.5]
    assert any("overridden" in n for n in body["notes"])
    assert wavelength_ratios(wave_case(MODEL2), 57)[-1] == 2.0
    with pytest.raises(InputError) as refused:
        wavelength_ratios(wave_case(MODEL2), 60)       # 60 + the named ratios > 60
    assert refused.value.field == "n_wavelengths"
    assert len(list_cases()) == 2


def test_get_case_and_its_refusals(keyed_client):
    answer = keyed_client.get(f"/v1/panel-cases/{MODEL2}?speed_kn=0&n_wavelengths=4",
                              headers=READ)
    assert answer.status_code == 200, answer.text
    body = answer.json()
    assert body["case"]["name"] == MODEL2 and body["request"]["speed_kn"] == 0.0
    assert body["speed_m_s"] == 0.0 and body["n_wavelengths"] == 7   # + 1.0, 1.2, 1.3
    PanelWavesRequest.model_validate(body["request"])
    missing = keyed_client.get("/v1/panel-cases/no_such_case", headers=READ)
    assert missing.status_code == 404
    detail = missing.json()["detail"][0]
    assert detail["field"] == "name" and MODEL1 in detail["reason"]
    for query, field in (("speed_kn=-1", "speed_kn"), ("speed_kn=61", "speed_kn"),
                         ("speed_kn=fast", "speed_kn"), ("n_wavelengths=1", "n_wavelengths"),
                         ("n_wavelengths=60", "n_wavelengths")):
        bad = keyed_client.get(f"/v1/panel-cases/{MODEL1}?{query}", headers=READ)
        assert bad.status_code == 422, (query, bad.text)
        assert bad.json()["detail"][0]["field"] == field, (query, bad.text)


@pytest.mark.parametrize("name", [MODEL1, MODEL2])
def test_the_produced_body_is_accepted(keyed_client, name):
    body = keyed_client.get(f"/v1/panel-cases/{name}", headers=READ).json()["request"]
    posted = keyed_client.post("/v1/panel-runs", json=body, headers=KEYS)
    assert posted.status_code == 202, posted.text
    job = posted.json()
    assert job["problem"] == "waves" and job["status"] == "queued"     # not run here
    refused = keyed_client.post("/v1/panel-runs", json=body, headers=READ)
    assert refused.status_code == 403
