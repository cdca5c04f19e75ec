"""Default radii of gyration by ship type against the published formulas and tables, and the
check's answer naming the default it used and its source."""

from __future__ import annotations

import math

import pytest

from solver.errors import InputError
from solver.ukc.gyration import SHIP_TYPES, default_radii

G = 9.80665
L, B, D = 280.0, 40.0, 12.0  # a post-Panamax box ship / a Suezmax tanker at full load


def test_unspecified_keeps_the_imo_weather_criterion_roll_period_and_the_box_pitch():
    radii = default_radii("unspecified", L, B, D)
    c = 0.373 + 0.023 * B / D - 0.043 * L / 100.0  # IMO 2008 IS Code Part A 2.3
    # T = 2 C B / sqrt(GM) is the period of r44 = T sqrt(g GM) / (2 pi), for any GM
    gm = 1.7
    period = 2.0 * c * B / math.sqrt(gm)
    assert radii.roll_radius_m == pytest.approx(period * math.sqrt(G * gm) / (2.0 * math.pi))
    assert radii.pitch_radius_m == pytest.approx(L / math.sqrt(12.0))
    assert "IMO 2008" in radii.roll_source and "Jensen, Mansour & Olsen" in radii.pitch_source


@pytest.mark.parametrize("ship_type", ["tanker", "bulk_carrier"])
def test_tankers_and_bulk_carriers_take_the_csr_full_load_roll_radius(ship_type):
    radii = default_radii(ship_type, L, B, D)
    kr = 0.35 * B  # IACS CSR 2015 Pt 1 Ch 4 Sec 3 Table 1 / Table 2, full load
    gm = 0.12 * B  # the tables' GM of the same condition
    csr_period = 2.3 * math.pi * kr / math.sqrt(G * gm)  # [2.1.1]
    assert 2.0 * math.pi * radii.roll_radius_m / math.sqrt(G * gm) == pytest.approx(csr_period)
    assert radii.roll_radius_m == pytest.approx(0.4025 * B)
    assert radii.pitch_radius_m == pytest.approx(0.25 * L)
    assert "IACS Common Structural Rules" in radii.roll_source
    assert "Journee & Massie 2001" in radii.pitch_source


@pytest.mark.parametrize("ship_type", ["container_ship", "general_cargo", "ro_ro_passenger",
                                       "lng_carrier"])
def test_other_types_take_the_imo_roll_radius_and_a_quarter_length_pitch(ship_type):
    radii = default_radii(ship_type, L, B, D)
    assert radii.roll_radius_m == pytest.approx(default_radii("unspecified", L, B, D)
                                                .roll_radius_m)
    assert radii.pitch_radius_m == pytest.approx(0.25 * L)
    assert 0.22 * L <= radii.pitch_radius_m <= 0.28 * L


def test_every_type_gives_radii_in_the_physical_range_and_an_unknown_one_is_refused():
    for ship_type in SHIP_TYPES:
        radii = default_radii(ship_type, L, B, D)
        assert 0.3 * B < radii.roll_radius_m < 0.45 * B  # with the added inertia
        assert 0.2 * L < radii.pitch_radius_m < 0.3 * L
    with pytest.raises(InputError) as info:
        default_radii("submarine", L, B, D)
    assert info.value.field == "ship.ship_type"


BODY = {
    "ship": {"name": "Box", "hull": {"library": "gourlay_containership"}, "speed_kn": 10.0,
             "draft_fwd_m": 11.8, "draft_aft_m": 12.0, "heading_deg": 250.0, "gm_m": 1.5},
    "water": {"charted_depth_m": 14.2, "water_level_m": 1.3},
    "waves": {"significant_height_m": 1.5, "peak_period_s": 9.0, "direction_deg": 340.0},
    "policy": {"net_ukc_m": 0.5},
    "outputs": {"max_speed": False, "max_draft": False, "speed_table": False},
}


def test_the_check_names_the_default_radii_it_used_and_their_source(client):
    def check(**ship):
        answer = client.post("/v1/ukc-checks", json={**BODY, "ship": {**BODY["ship"], **ship}})
        assert answer.status_code == 201, answer.text
        return answer.json()

    plain = check()
    used = [d for d in plain["defaults_used"] if "radius_m" in d]
    assert any("ship_type unspecified" in d and "IMO 2008" in d for d in used), used
    tanker = check(ship_type="tanker")
    roll = next(d for d in tanker["defaults_used"] if d.startswith("ship.roll_radius_m"))
    assert "IACS Common Structural Rules" in roll and "ship_type tanker" in roll
    pitch = next(d for d in tanker["defaults_used"] if d.startswith("ship.pitch_radius_m"))
    assert "0.25 L" in pitch
    # the radii move the roll at the bilges in beam seas
    bilge = lambda a: {p["name"]: p["allowances"]["wave_motion"]  # noqa: E731
                       for p in a["points"]}["bilge_port"]
    assert bilge(tanker) != pytest.approx(bilge(plain), rel=1e-6)
    given = check(ship_type="tanker", roll_radius_m=15.0, pitch_radius_m=70.0)
    assert not [d for d in given["defaults_used"] if "radius_m" in d]
    refused = client.post("/v1/ukc-checks", json={**BODY, "ship": {**BODY["ship"],
                                                                   "ship_type": "submarine"}})
    assert refused.status_code == 422
    assert refused.json()["detail"][0]["field"] == "ship.ship_type"
