"""``POST /v1/transits`` and ``ukc transit`` as a user runs them."""

from __future__ import annotations

import copy
import json
import subprocess
import sys

import pytest

from app.schemas.transit import TRANSIT_EXAMPLE

WINDOW = copy.deepcopy(TRANSIT_EXAMPLE)


def departure_body(time: str) -> dict:
    body = copy.deepcopy(TRANSIT_EXAMPLE)
    body.pop("window")
    body["departure"] = time
    return body


def test_a_window_is_answered_stored_and_served_as_json_csv_and_plots(client):
    first = client.post("/v1/transits", json=WINDOW)
    assert first.status_code == 201, first.text
    answer = first.json()
    window = answer["window"]
    assert answer["kind"] == "window" and answer["verdict"] == "go"
    assert len(window["departures"]) == 145  # 24 h every 10 min, both ends
    passing = [d["time"] for d in window["departures"] if d["verdict"] == "go"]
    assert window["latest_departure"] == passing[-1]
    assert window["open"][0]["from"] == passing[0]
    assert 0 < len(passing) < 145  # the tide closes the window twice a day here
    assert answer["route_length_m"] == 15000.0
    assert [p["name"] for p in answer["departure"]["points"]][0] == "Fairway buoy"
    again = client.post("/v1/transits", json=WINDOW)
    assert again.status_code == 200 and again.json()["id"] == answer["id"]
    csv_text = client.get(f"/v1/transits/{answer['id']}?format=csv").text
    assert csv_text.splitlines()[0].startswith("index,name,chainage_m,time")
    assert "departure,margin_m,verdict" in csv_text
    for fmt, magic in (("png", b"\x89PNG"), ("svg", b"<?xml")):
        plot = client.get(f"/v1/transits/{answer['id']}/plot.{fmt}")
        assert plot.status_code == 200 and plot.content.startswith(magic)
    assert client.get("/v1/transits").json()["total"] == 1
    assert client.get("/v1/ukc-checks").json()["total"] == 0  # kinds are kept apart


def test_one_departure_at_low_water_is_a_no_go_with_the_limiting_point(client):
    answer = client.post("/v1/transits", json=departure_body("2026-12-26T07:30:00Z")).json()
    assert answer["kind"] == "departure" and answer["verdict"] == "no_go"
    assert answer["departure"]["margin_m"] < 0.0
    assert answer["departure"]["limiting"]["name"] == "Bar"
    times = [p["time"] for p in answer["departure"]["points"]]
    assert times == sorted(times) and times[0].startswith("2026-12-26T07:30:00")


def test_waypoints_give_the_chainage_and_the_courses(client):
    body = departure_body("2026-12-26T03:00:00Z")
    body["route"] = {"points": [
        {"lat_deg": 51.40, "lon_deg": 3.00, "charted_depth_m": 15.0},
        {"lat_deg": 51.40, "lon_deg": 3.10, "charted_depth_m": 14.0},
        {"lat_deg": 51.45, "lon_deg": 3.10, "charted_depth_m": 14.5}]}
    body["water_level"].pop("latitude_deg")
    answer = client.post("/v1/transits", json=body)
    assert answer.status_code == 201, answer.text
    chainage = [p["chainage_m"] for p in answer.json()["departure"]["points"]]
    assert chainage[1] == pytest.approx(6966.0, rel=2e-3)  # 0.1 deg of longitude at 51.4 N
    assert chainage[2] - chainage[1] == pytest.approx(5560.0, rel=2e-3)


@pytest.mark.parametrize(("change", "field"), [
    ({"route": {"points": [{"chainage_m": 0.0, "charted_depth_m": 14.0},
                           {"chainage_m": 0.0, "charted_depth_m": 14.0}]}},
     "route.points[1].chainage_m"),
    ({"water_level": {"series": [{"time": "2026-12-26T00:00:00Z", "water_level_m": 1.0},
                                 {"time": "2026-12-26T01:00:00Z", "water_level_m": 1.2}]}},
     "water_level.series"),
    ({"water_level": {"constituents": [{"name": "XX9", "amplitude_m": 1.0,
                                        "phase_deg": 0.0}], "latitude_deg": 51.0}},
     "water_level.constituents[0].name"),
    ({"window": {"from": "2026-12-27T00:00:00Z", "to": "2026-12-26T00:00:00Z"}}, "window"),
    ({"window": {"from": "2026-12-26T00:00:00", "to": "2026-12-27T00:00:00Z"}},
     "window.from"),
    ({"departure": "2026-12-26T00:00:00Z"}, ""),
])
def test_bad_transits_are_a_422_naming_the_field(client, change, field):
    refused = client.post("/v1/transits", json={**copy.deepcopy(WINDOW), **change})
    assert refused.status_code == 422, refused.text
    assert refused.json()["detail"][0]["field"].startswith(field), refused.json()


def ukc(*args):
    return subprocess.run([sys.executable, "-m", "app.cli", *args], capture_output=True,
                          text=True, timeout=1800)  # a hang guard only


def test_cli_transit_prints_the_window_and_exits_by_verdict(tmp_path):
    request, plot, csv_path = tmp_path / "t.json", tmp_path / "t.png", tmp_path / "t.csv"
    request.write_text(json.dumps(WINDOW))
    go = ukc("transit", str(request), "--plot", str(plot), "--csv", str(csv_path))
    assert go.returncode == 0, go.stderr
    assert "latest safe departure" in go.stdout and go.stdout.strip().splitlines()[-1].startswith(
        "GO: departure")
    assert plot.read_bytes()[:4] == b"\x89PNG" and csv_path.read_text().startswith("index,")
    request.write_text(json.dumps(departure_body("2026-12-26T07:30:00Z")))
    no_go = ukc("transit", str(request))
    assert no_go.returncode == 3 and "NO GO" in no_go.stdout


def test_a_ship_too_deep_for_the_bar_gets_a_window_of_no_go_not_a_refusal(client):
    body = {**copy.deepcopy(WINDOW), "ship": {**TRANSIT_EXAMPLE["ship"], "draft_aft_m": 15.0}}
    answer = client.post("/v1/transits", json=body)
    assert answer.status_code == 201, answer.text
    window = answer.json()["window"]
    assert answer.json()["verdict"] == "no_go" and window["open"] == []
    assert "latest_departure" not in window
    assert all(d["margin_m"] < 0.0 for d in window["departures"])


def test_a_transit_whose_solver_term_turns_nan_is_a_clean_422_and_not_stored(client,
                                                                             monkeypatch):
    """As for the check: a non-finite term anywhere along the route is refused by name."""
    import math

    from solver.ukc import check as solver_check

    squat = solver_check.squat_term

    def broken(*args, **kwargs):
        values, *rest = squat(*args, **kwargs)
        return (values * math.nan, *rest)

    monkeypatch.setattr(solver_check, "squat_term", broken)
    refused = client.post("/v1/transits", json=departure_body("2026-12-26T03:00:00Z"))
    assert refused.status_code == 422, refused.text
    detail = refused.json()["detail"][0]
    assert detail["type"] == "not_finite" and detail["field"].startswith("result.")
    assert "null" not in refused.text and "NaN" not in refused.text
    assert client.get("/v1/transits").json()["total"] == 0


PROFILE = [{"chainage_m": 5000.0, "charted_depth_m": 12.2},
           {"chainage_m": 6500.0, "charted_depth_m": 13.4},
           {"chainage_m": 8000.0, "charted_depth_m": 12.9}]
"""A survey along the leg from the Bar (4000 m, 12.6 m) to the Inner channel (9000 m, 13.1 m)."""
EXPECTED_DEPTHS = {
    # each sample at its own depth
    "linear": [12.6, 12.2, 13.4, 12.9],
    # each at the least of the segments beside it: Bar min(12.6, 12.2); 5000 m min(12.6, 12.2,
    # 13.4); 6500 m min(12.2, 13.4, 12.9); 8000 m min(13.4, 12.9, 13.1 at the Inner channel)
    "least": [12.2, 12.2, 12.2, 12.9],
}


def profile_body(between: str, profile) -> dict:
    body = copy.deepcopy(WINDOW)
    body["window"] = {"from": "2026-12-26T00:00:00Z", "to": "2026-12-26T12:00:00Z",
                      "step_s": 1200}
    body["route"]["points"][1]["depth_profile"] = profile
    body["route"]["depth_between"] = between
    return body


def brute_force_body(between: str) -> dict:
    """The same leg as separate route points, at the depths the rule gives them."""
    body = profile_body(between, None)
    points = body["route"]["points"]
    bar = points[1]
    bar.pop("depth_profile")
    depths = EXPECTED_DEPTHS[between]
    samples = [{**bar, "name": None, "chainage_m": s["chainage_m"], "charted_depth_m": d}
               for s, d in zip(PROFILE, depths[1:], strict=True)]
    points[1:2] = [{**bar, "charted_depth_m": depths[0]}, *samples]
    return body


def numbers(answer: dict) -> dict:
    keys = ("chainage_m", "time", "water_level_m", "depth_m", "net_ukc_m", "margin_m",
            "keel_point", "limiting_term", "allowances", "verdict")
    return {"points": [{k: p[k] for k in keys} for p in answer["departure"]["points"]],
            "departures": answer["window"]["departures"], "open": answer["window"]["open"],
            "verdict": answer["verdict"]}


@pytest.mark.parametrize("between", ["least", "linear"])
def test_a_depth_profile_is_its_samples_evaluated_as_separate_route_points(between):
    from app.schemas.transit import TransitRequest
    from app.services.transit import compute_transit

    def solve(body):
        return compute_transit(TransitRequest.model_validate_json(json.dumps(body)))

    with_profile = solve(profile_body(between, PROFILE))
    brute = solve(brute_force_body(between))
    assert [p["chainage_m"] for p in with_profile["departure"]["points"]] == [
        0.0, 4000.0, 5000.0, 6500.0, 8000.0, 9000.0, 15000.0]
    assert numbers(with_profile) == numbers(brute)
    charted = [p["depth_m"] - p["water_level_m"] for p in with_profile["departure"]["points"]]
    assert charted[1:5] == pytest.approx(EXPECTED_DEPTHS[between])
    # the CSV form is the same profile
    text = "chainage_m,charted_depth_m\n" + "".join(
        f"{s['chainage_m']},{s['charted_depth_m']}\n" for s in PROFILE)
    assert numbers(solve(profile_body(between, text))) == numbers(with_profile)


def test_the_least_rule_is_never_deeper_than_linear_and_a_shoal_between_samples_counts(client):
    least = client.post("/v1/transits", json=profile_body("least", PROFILE)).json()
    linear = client.post("/v1/transits", json=profile_body("linear", PROFILE)).json()
    assert least["id"] != linear["id"]  # the rule is part of the cached request
    pairs = list(zip(least["window"]["departures"], linear["window"]["departures"],
                     strict=True))
    assert all(a["margin_m"] <= b["margin_m"] + 1e-12 for a, b in pairs)
    assert any(a["margin_m"] < b["margin_m"] - 1e-3 for a, b in pairs)  # the shoal counts


@pytest.mark.parametrize(("profile", "field", "words"), [
    ([{"chainage_m": 9500.0, "charted_depth_m": 12.0}], "route.points[1].depth_profile[0]"
     ".chainage_m", "not inside the leg"),
    ([{"chainage_m": 4000.0, "charted_depth_m": 12.0}], "route.points[1].depth_profile[0]"
     ".chainage_m", "not inside the leg"),
    ([{"chainage_m": 6000.0, "charted_depth_m": 12.0},
      {"chainage_m": 5000.0, "charted_depth_m": 12.0}], "route.points[1].depth_profile",
     "must increase"),
    ([{"chainage_m": 6000.0, "charted_depth_m": 0.0}], "route.points[1].depth_profile[0]"
     ".charted_depth_m", "greater than or equal to 0.1"),
    ("5000,12.0\n6000,1e9\n", "route.points[1].depth_profile", "line 2: charted_depth_m"),
    ("5000;12.0\n", "route.points[1].depth_profile", "line 1"),
    ("", "route.points[1].depth_profile", "no chainage_m,charted_depth_m line"),
    ([], "route.points[1].depth_profile", "at least 1 item"),
])
def test_a_bad_depth_profile_is_a_422_naming_the_field(client, profile, field, words):
    refused = client.post("/v1/transits", json=profile_body("least", profile))
    assert refused.status_code == 422, refused.text
    detail = refused.json()["detail"][0]
    assert detail["field"] == field and words in detail["reason"], detail


def test_the_last_route_point_takes_no_depth_profile(client):
    body = profile_body("least", None)
    body["route"]["points"][1].pop("depth_profile")
    body["route"]["points"][-1]["depth_profile"] = PROFILE
    refused = client.post("/v1/transits", json=body)
    assert refused.status_code == 422
    assert "last route point starts no leg" in refused.json()["detail"][0]["reason"]
