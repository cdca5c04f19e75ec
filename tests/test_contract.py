"""Contract drifts schemathesis found (issue 16 item 10), each pinned by a plain request: a
405's ``Allow`` lists every method of the path, an unreadable body says why (nesting too deep is
not "not UTF-8"), a channel without ``kind`` is open as the schema says, a JSON batch reports
its invalid cases instead of refusing them (the schema says so), ``since``/``until`` are ISO
dates or times, never epoch numbers."""

from __future__ import annotations

import pytest

from app.schemas.encounter import ENCOUNTER_EXAMPLE

SHIP = {"hull": {"library": "gourlay_containership"}, "speed_kn": 12.0}


@pytest.mark.parametrize(("method", "path", "allow"), [
    ("PUT", "/v1/ships", "GET, POST"),
    ("PATCH", "/v1/jobs/some-id", "DELETE, GET"),
    ("PUT", "/v1/keys", "GET, POST"),
    ("DELETE", "/v1/squat", "POST"),
    ("POST", "/healthz", "GET"),
])
def test_a_405_allows_every_method_of_the_path(client, method, path, allow):
    response = client.request(method, path)
    assert response.status_code == 405
    assert response.headers["Allow"] == allow
    assert response.json()["detail"][0]["type"] == "http_error"


@pytest.mark.parametrize(("body", "kind", "words"), [
    (b"[" * 100_000 + b"]" * 100_000, "json_too_deep", "nested too deeply"),
    (b'{"ship": "\xff"}', "json_invalid", "not valid UTF-8"),
    (b'{bad json', "json_invalid", "not valid JSON (at character 1: Expecting property name"),
])
def test_an_unreadable_body_says_why(client, body, kind, words):
    response = client.post("/v1/squat", content=body,
                           headers={"Content-Type": "application/json"})
    assert response.status_code == 422
    [detail] = response.json()["detail"]
    assert (detail["field"], detail["type"]) == ("body", kind)
    assert words in detail["reason"]


def test_a_channel_without_kind_is_open(client):
    answers = [client.post("/v1/squat", json={"ship": SHIP, "water": {
        "depth_m": 15.0, "channel": channel}}) for channel in ({}, {"kind": "open"})]
    assert [a.status_code for a in answers] == [200, 200]
    assert answers[0].json()["sinkage_lcf_m"] == answers[1].json()["sinkage_lcf_m"]
    refused = client.post("/v1/squat", json={"ship": SHIP, "water": {
        "depth_m": 15.0, "channel": {"kind": "river"}}})
    assert refused.status_code == 422
    assert refused.json()["detail"][0]["field"] == "water.channel"


def test_a_json_batch_reports_an_invalid_case_and_its_schema_says_so(client):
    invalid = {k: v for k, v in ENCOUNTER_EXAMPLE.items() if k != "separation_m"}
    answer = client.post("/v1/batches", json=[ENCOUNTER_EXAMPLE, invalid])
    assert answer.status_code == 202, answer.text
    assert answer.json()["valid_cases"] == 1
    assert answer.json()["invalid_rows"][0]["row"] == 2
    body = client.get("/openapi.json").json()["paths"]["/v1/batches"]["post"]["requestBody"]
    for variant in body["content"]["application/json"]["schema"]["oneOf"]:
        items = (variant.get("properties", {}).get("cases") or variant)["items"]
        assert {"$ref": "#/components/schemas/EncounterRequest"} in items["anyOf"]
        assert {} in items["anyOf"]  # any value: an invalid case is reported, not refused


@pytest.mark.parametrize("value", ["1700000000", "1700000000.5", "-1"])
def test_since_and_until_refuse_epoch_numbers(client, value):
    for name in ("since", "until"):
        response = client.get("/v1/encounters", params={name: value})
        assert response.status_code == 422
        assert response.json()["detail"][0]["field"] == name
        assert "epoch" in response.json()["detail"][0]["reason"]


@pytest.mark.parametrize("content_type", ["application/x-www-form-urlencoded", "text/plain"])
def test_a_body_that_is_not_json_is_a_415_naming_the_media_type(client, content_type):
    response = client.post("/v1/squat", content=b"ship=1",
                           headers={"Content-Type": content_type})
    assert response.status_code == 415, response.text
    [detail] = response.json()["detail"]
    assert detail["field"] == "body" and detail["type"] == "unsupported_media_type"
    assert content_type in detail["reason"] and "application/json" in detail["reason"]


def test_a_201_names_what_it_stored_in_location(client):
    from app.schemas.ukc import UKC_CHECK_EXAMPLE

    for path, body in (("/v1/encounters", ENCOUNTER_EXAMPLE), ("/v1/ukc-checks", UKC_CHECK_EXAMPLE),
                       ("/v1/ships", {"name": "Alpha", "hull": {"library": "wigley"}})):
        created = client.post(path, json=body)
        assert created.status_code == 201, created.text
        location = created.headers["location"]
        assert location == f"{path}/{created.json()['id']}"
        assert client.get(location).status_code == 200
    again = client.post("/v1/encounters", json=ENCOUNTER_EXAMPLE)
    assert again.status_code == 200 and "location" not in again.headers  # cached: nothing new
