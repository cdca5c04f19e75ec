"""``POST /v1/ukc-checks`` and ``ukc check`` as a user runs them."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

BODY = {
    "ship": {"name": "Box", "hull": {"library": "gourlay_containership"}, "speed_kn": 10.0,
             "draft_fwd_m": 11.8, "draft_aft_m": 12.0, "heading_deg": 250.0, "gm_m": 1.5},
    "water": {"charted_depth_m": 14.2, "water_level_m": 1.3, "density_kg_m3": 1012.0},
    "heel": {"turn_radius_m": 1500.0},
    "allowances_m": {"survey": 0.2, "siltation": 0.1},
    "policy": {"net_ukc_m": 0.5, "net_ukc_percent_of_draft": 10.0, "rule": "max"},
}


def test_a_check_is_answered_stored_and_served_from_the_cache(client):
    first = client.post("/v1/ukc-checks", json=BODY)
    assert first.status_code == 201, first.text
    answer = first.json()
    assert answer["verdict"] == "go" and answer["cached"] is False
    assert [p["name"] for p in answer["points"]] == ["bow", "stern", "bilge_port",
                                                       "bilge_starboard", "least"]
    assert answer["depth_m"] == pytest.approx(15.5)
    assert answer["required_net_ukc_m"] == pytest.approx(0.1 * answer["static_draft_m"])
    assert answer["margin_m"] == pytest.approx(answer["least_net_ukc_m"]
                                               - answer["required_net_ukc_m"])
    assert set(answer["allowances"]) >= {"fresh_water", "squat", "heel", "wave_motion",
                                         "survey", "siltation"}
    assert answer["allowances"]["fresh_water"]["value_m"] > 0.0  # 1012 kg/m3 water
    assert answer["max_speed_kn"] >= 10.0 and answer["max_draft_m"] > 12.0
    assert answer["speed_table"][0]["speed_kn"] == 3.0
    assert answer["speed_table"][-1]["speed_kn"] == 10.0
    assert set(answer["timings"]) >= {"check_ms", "max_speed_ms", "max_draft_ms", "total_ms"}
    again = client.post("/v1/ukc-checks", json=BODY)
    assert again.status_code == 200 and again.json()["cached"] is True
    assert again.json()["id"] == answer["id"]
    stored = client.get(f"/v1/ukc-checks/{answer['id']}")
    assert stored.status_code == 200 and stored.json()["margin_m"] == answer["margin_m"]
    listing = client.get("/v1/ukc-checks", params={"verdict": "go"}).json()
    assert listing["total"] == 1 and listing["items"][0]["ship_name"] == "Box"
    assert client.get("/v1/ukc-checks/nope").status_code == 404


def test_a_no_go_names_the_limiting_term_and_point(client):
    body = {**BODY, "ship": {**BODY["ship"], "speed_kn": 14.0},
            "water": {"charted_depth_m": 12.8, "water_level_m": 0.4}}
    answer = client.post("/v1/ukc-checks", json=body).json()
    assert answer["verdict"] == "no_go" and answer["margin_m"] < 0.0
    assert answer["limiting"]["term"] in answer["points"][0]["allowances"]
    assert "max_speed_kn" not in answer or answer["max_speed_kn"] < 14.0


def test_a_passing_ship_raises_the_squat_term(client):
    alone = client.post("/v1/ukc-checks", json=BODY).json()
    passing = client.post("/v1/ukc-checks", json={
        **BODY, "other": {"hull": {"library": "gourlay_bulk_carrier"}, "speed_kn": 8.0},
        "separation_m": 150.0, "outputs": {"max_draft": False, "speed_table": False}}).json()
    assert passing["allowances"]["squat"]["method"] == "slender_body_passing"
    assert passing["least_net_ukc_m"] < alone["least_net_ukc_m"]


@pytest.mark.parametrize(("change", "field", "words"), [
    ({"water": {"charted_depth_m": 10.0, "water_level_m": 0.5}}, "water.depth_m", "aground"),
    ({"policy": {}}, "policy", "at least one criterion"),
    ({"policy": {"preset": "nope"}}, "policy", "unknown preset"),
    ({"water": {"charted_depth_m": 14.0, "depth_m": 15.0}}, "water", "either depth_m"),
    ({"water": {"charted_depth_m": -1.0}}, "water.charted_depth_m", "greater than"),
    ({"ship": {**BODY["ship"], "draft_fwd_m": 1e308}}, "ship.draft_fwd_m", "less than"),
    ({"other": {"hull": {"library": "wigley"}, "speed_kn": 8.0}}, "", "separation_m"),
    ({"allowances_m": {"squat": 0.5}}, "allowances_m", "computed term"),
    ({"methods": {"squat": "magic"}}, "methods", "squat must be one of"),
    ({"heel": {}}, "heel", "give angle_deg"),
])
def test_bad_input_is_a_422_naming_the_field(client, change, field, words):
    refused = client.post("/v1/ukc-checks", json={**BODY, **change})
    assert refused.status_code == 422, refused.text
    detail = refused.json()["detail"][0]
    assert detail["field"].startswith(field) and words in detail["reason"], detail


def test_openapi_declares_the_physical_ranges(client):
    schema = client.get("/openapi.json").json()["components"]["schemas"]
    water = schema["UkcWaterSpec"]["properties"]
    depth = water["charted_depth_m"]["anyOf"][0]
    assert depth["minimum"] == 0.1 and depth["maximum"] == 1000.0


def ukc(*args):
    return subprocess.run([sys.executable, "-m", "app.cli", *args], capture_output=True,
                          text=True, timeout=1800)  # a hang guard only


def test_cli_check_exit_codes_and_the_api_answer(tmp_path, client):
    go = ukc("check", "--hull", "gourlay_containership", "--speed-kn", "10", "--draft-fwd-m",
             "11.8", "--draft-aft-m", "12", "--charted-depth-m", "14.2", "--water-level-m",
             "1.3", "--density-kg-m3", "1012", "--gm-m", "1.5", "--turn-radius-m", "1500",
             "--allowance", "survey=0.2", "--allowance", "siltation=0.1", "--net-ukc-m", "0.5",
             "--net-ukc-percent", "10", "--json")
    assert go.returncode == 0, go.stderr
    cli_answer = json.loads(go.stdout)
    api_answer = client.post("/v1/ukc-checks", json={**BODY, "ship": {
        **BODY["ship"], "heading_deg": 0.0, "name": None}}).json()
    assert cli_answer["margin_m"] == pytest.approx(api_answer["margin_m"], rel=1e-12)
    request = tmp_path / "check.json"
    request.write_text(json.dumps({**BODY, "water": {"charted_depth_m": 12.9,
                                                     "water_level_m": 0.2}}))
    no_go = ukc("check", str(request))
    assert no_go.returncode == 3, no_go.stderr
    assert no_go.stdout.strip().splitlines()[-1].startswith("NO GO: margin -")
    bad = ukc("check", "--hull", "gourlay_containership", "--speed-kn", "10",
              "--charted-depth-m", "-2", "--net-ukc-m", "1")
    assert bad.returncode == 2
    lines = [line for line in bad.stderr.splitlines() if line.startswith("error:")]
    assert lines and "water.charted_depth_m" in lines[0]


def test_waves_take_their_allowance_at_every_point_and_beam_seas_load_the_bilges(client):
    body = {**BODY, "outputs": {"max_speed": False, "max_draft": False, "speed_table": False}}
    head = client.post("/v1/ukc-checks", json={**body, "waves": {
        "significant_height_m": 1.5, "peak_period_s": 9.0, "direction_deg": 250.0}}).json()
    beam = client.post("/v1/ukc-checks", json={**body, "waves": {
        "significant_height_m": 1.5, "peak_period_s": 9.0, "direction_deg": 340.0}}).json()
    calm = client.post("/v1/ukc-checks", json=body).json()
    for answer in (head, beam):
        assert answer["allowances"]["wave_motion"]["value_m"] > 0.0
        assert answer["least_net_ukc_m"] < calm["least_net_ukc_m"]
        # the default method: heave, pitch and sway-roll by strip theory in the depth
        assert "Salvesen, Tuck & Faltinsen 1970" in answer["allowances"]["wave_motion"][
            "source"]
    bilge = {p["name"]: p["allowances"]["wave_motion"] for p in beam["points"]}
    assert bilge["bilge_port"] != bilge["bilge_starboard"]  # roll lowers one side more
    head_points = {p["name"]: p["allowances"]["wave_motion"] for p in head["points"]}
    assert head_points["bow"] > head_points["bilge_port"]  # pitch lowers the ends


@pytest.mark.parametrize("waves", [
    {"significant_height_m": 9.0, "peak_period_s": 3.0},  # steeper than breaking
    {"significant_height_m": 14.0, "peak_period_s": 12.0},  # higher than the depth allows
])
def test_impossible_waves_are_refused_naming_the_field(client, waves):
    refused = client.post("/v1/ukc-checks", json={**BODY, "waves": waves})
    assert refused.status_code == 422, refused.text
    assert refused.json()["detail"][0]["field"].startswith("waves."), refused.json()


def test_the_policy_presets_are_listed_and_usable(client):
    presets = client.get("/v1/policy-presets").json()["items"]
    names = {p["name"] for p in presets}
    assert {"net_10_percent", "net_15_percent_min_1_5_m", "pianc_gross_1_10"} <= names
    for preset in presets:
        answer = client.post("/v1/ukc-checks", json={**BODY, "policy": {"preset": preset["name"]},
                                                     "outputs": {"max_speed": False,
                                                                 "max_draft": False}})
        assert answer.status_code == 201, answer.text
        assert answer.json()["policy"] == preset["policy"]


def test_a_check_whose_solver_term_turns_nan_is_a_clean_422_and_not_stored(client,
                                                                           monkeypatch):
    """A term that is not a number (the theory broken inside the declared ranges) is refused
    by name -- never a NaN or a null in the body -- and nothing is stored."""
    import math

    from solver.ukc import check as solver_check

    squat = solver_check.squat_term

    def broken(*args, **kwargs):
        values, *rest = squat(*args, **kwargs)
        return (values * math.nan, *rest)

    monkeypatch.setattr(solver_check, "squat_term", broken)
    refused = client.post("/v1/ukc-checks", json=BODY)
    assert refused.status_code == 422, refused.text
    detail = refused.json()["detail"][0]
    assert detail["type"] == "not_finite" and detail["field"].startswith("result.")
    assert "nan" in detail["reason"] and "null" not in refused.text and "NaN" not in refused.text
    assert client.get("/v1/ukc-checks").json()["total"] == 0
