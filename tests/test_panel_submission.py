"""Bounded submission-time work for wave runs (issue 16 item 6, first half): ``POST
/v1/panel-runs`` estimates the panel counts and memory from the mesh parameters instead of
meshing the free surface, so that even the largest run answers at once; what only the exact
plan can refuse is refused in the job, on the job, without retries."""

from __future__ import annotations

import threading

import numpy as np
import pytest

from app.schemas.panel_run import (
    PANEL_WAVES_EXAMPLE,
    PANEL_WAVES_PAIR_EXAMPLE,
    PANEL_WAVES_SPEED_EXAMPLE,
)
from app.services import panel_waves
from solver.panel import freesurface, problems
from solver.panel.freesurface import FreeSurfaceOptions
from solver.panel.problems import estimate_wave_meshes, plan_wave_meshes
from tests.test_batches import run_one_job

KEYS = {"X-API-Key": "c-key"}
HANG_GUARD_S = 120.0

ISSUE_RUN = {**{k: v for k, v in PANEL_WAVES_EXAMPLE.items() if k != "wavelength_over_length"},
             "speed_kn": 10.0,
             "headings_deg": [float(h) for h in np.linspace(90.0, 270.0, 12)],
             "frequencies_rad_s": [float(w) for w in np.linspace(0.3, 2.0, 60)],
             "mesh": {"panels_length": 60, "panels_girth": 12, "panels_per_wavelength": 12}}
"""The submission of the issue: 60 frequencies, 12 headings, a 60 x 12 mesh, 10 kn (86-325 s
inside the request before its 422)."""


@pytest.fixture
def no_meshing(monkeypatch):
    """Building a free surface or planning the meshes during the request fails the test."""
    def refuse(*args, **kwargs):
        raise AssertionError("the submission built a free-surface mesh")

    for module, name in ((freesurface, "free_surface_mesh"), (problems, "free_surface_mesh"),
                         (problems, "plan_wave_meshes")):
        monkeypatch.setattr(module, name, refuse)


def post(client, body) -> dict:
    """POST the run from a thread joined with a hang guard (not a speed limit)."""
    answer = {}
    thread = threading.Thread(target=lambda: answer.update(
        response=client.post("/v1/panel-runs", json=body, headers=KEYS)), daemon=True)
    thread.start()
    thread.join(HANG_GUARD_S)
    assert not thread.is_alive(), "the submission did not answer"
    return answer["response"]


def test_the_issues_run_is_refused_from_the_estimate_without_meshing(keyed_client, no_meshing):
    answer = post(keyed_client, ISSUE_RUN)
    assert answer.status_code == 422, answer.text
    detail = answer.json()["detail"][0]
    assert detail["field"] == "mesh"
    assert "dense matrices" in detail["reason"] and "GiB" in detail["reason"]


def test_a_large_feasible_run_is_queued_without_meshing(keyed_client, no_meshing):
    body = {**ISSUE_RUN, "speed_kn": 0.0, "frequencies_rad_s": ISSUE_RUN["frequencies_rad_s"][:20],
            "mesh": {"panels_length": 30, "panels_girth": 6, "panels_per_wavelength": 6}}
    answer = post(keyed_client, body)
    assert answer.status_code == 202, answer.text
    assert answer.json()["status"] == "queued"


def test_what_only_the_exact_plan_refuses_fails_on_the_job_at_once(keyed_client, monkeypatch):
    """A memory limit between the estimate (a lower bound) and the exact plan: accepted, then
    failed by the worker on its first attempt, the reason on the job."""
    monkeypatch.setattr(panel_waves, "MEMORY_LIMIT_BYTES", 80e6)
    answer = post(keyed_client, PANEL_WAVES_SPEED_EXAMPLE)
    assert answer.status_code == 202, answer.text
    run_one_job(keyed_client)
    job = keyed_client.get(f"/v1/jobs/{answer.json()['id']}", headers=KEYS).json()
    assert job["status"] == "failed" and job["attempts"] == 1, job
    assert "dense matrices" in job["error"] and "not retried" in job["message"]


@pytest.mark.parametrize("body", [
    PANEL_WAVES_EXAMPLE, PANEL_WAVES_PAIR_EXAMPLE, PANEL_WAVES_SPEED_EXAMPLE,
    {**PANEL_WAVES_SPEED_EXAMPLE, "depth_m": None, "frequencies_rad_s": [1.0, 2.0, 4.0]},
    {**PANEL_WAVES_SPEED_EXAMPLE, "speed_kn": 0.0, "headings_deg": [180.0, 135.0],
     "mesh": {"panels_length": 200, "panels_girth": 40, "panels_per_wavelength": 20}}])
def test_the_estimate_is_a_lower_bound_of_the_plan(body):
    from app.schemas.panel_run import PanelWavesRequest

    request = PanelWavesRequest.model_validate(body)
    hulls, _names, meshes, _bodies, _refs, _warnings = panel_waves.build_wave_ships(request)
    merged = meshes[0] if len(meshes) == 1 else meshes[0].merged(meshes[1])
    frequencies = panel_waves.run_frequencies(request, hulls[0].lpp_m)
    options = FreeSurfaceOptions(panels_per_wavelength=request.mesh.panels_per_wavelength,
                                 kelvin_panels=request.mesh.kelvin_panels)
    kwargs = {"free_surface": options,
              "radiation_condition": panel_waves.radiation_condition(request),
              "memory_limit_bytes": 1e15, "speed_m_s": frequencies.speed_m_s,
              "headings": frequencies.headings}
    estimate = estimate_wave_meshes(merged, frequencies.solved, request.depth_m, **kwargs)
    plans = plan_wave_meshes(merged, frequencies.solved, request.depth_m, **kwargs)
    finest = max(plans, key=lambda plan: plan.omega.max())
    assert merged.n_panels < estimate.n_panels <= finest.n_panels
    assert estimate.n_free <= finest.domain.free_surface.n_panels
    assert estimate.memory_bytes <= finest.memory_bytes
