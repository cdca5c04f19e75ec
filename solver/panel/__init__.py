"""3-D Rankine source panel method (Yuan, Incecik & Day 2014): meshes, influence coefficients,
problems, motions.

- :mod:`solver.panel.mesh` -- the immutable :class:`PanelMesh` (flat quadrilateral panels,
  normals into the fluid), meshes of any :class:`solver.hull.SectionHull` (Lewis sections) and
  of STL surfaces clipped at a waterline;
- :mod:`solver.panel.bodies` -- spheres, spheroids, the floating hemisphere, boxes and vertical
  cylinders for validation;
- :mod:`solver.panel.gdf` -- WAMIT GDF files;
- :mod:`solver.panel.influence` -- potential and velocity influence coefficients of constant
  source panels (exact near field, multipoles far away), image systems for the seabed
  (Yuan, Incecik & Day 2014 eq 39) and the free-surface limits, built once per geometry; the
  rigid-body Neumann problem (added masses at zero and infinite frequency, unbounded fluid, walls);
- :mod:`solver.panel.radiation` -- the Doppler-shifted radiation condition
  (Yuan, Incecik & Day 2014 eq 10-27);
- :mod:`solver.panel.freesurface` -- meshes of the free surface (z = 0 around the bodies'
  waterlines, graded O-grids joined across a gap) and of the control surface down to the
  seabed;
- :mod:`solver.panel.problems` -- radiation and diffraction of one or two bodies at zero speed
  in finite depth (Yuan, Incecik & Day 2014 eq 2-9, 27-34), Haskind excitation, wave elevation
  (eq 37);
- :mod:`solver.panel.layer` -- influence coefficients between a rigid lid and the seabed,
  exact at any distance (image sum near, eigenfunction expansion far);
- :mod:`solver.panel.encounter` -- the 3-D squat of one ship and of two ships passing;
- :mod:`solver.panel.coefficients` -- :class:`WaveCoefficients`, the labelled added mass,
  damping and excitation of bodies in waves;
- :mod:`solver.panel.motions` -- rigid-body mass and restoring matrices and the coupled motions
  (Yuan, Incecik & Day 2014 eq 35-36, 42);
- :mod:`solver.panel.cases` -- the bundled two-ship wave cases of Yuan, Incecik & Day 2014 section 5
  (Tables 1-3): hulls, mass properties, restraints, roll damping, set-up corrections, placement;
- :mod:`solver.panel.dataset` -- xarray datasets, netCDF and JSON summaries of a wave run
  (imported on its own: it brings xarray).
"""

from solver.panel.bodies import (
    bottom_mounted_cylinder_mesh,
    box_mesh,
    hemisphere_mesh,
    sphere_mesh,
    spheroid_mesh,
    vertical_cylinder_mesh,
    wigley_mesh,
)
from solver.panel.cases import (
    WAVE_CASES,
    SetupCorrections,
    ShipCase,
    ShipPlacement,
    WaveCase,
    place_ship,
    setup_matrices,
    wave_case,
    wave_case_names,
)
from solver.panel.coefficients import WaveCoefficients
from solver.panel.encounter import MeshDensity, panel_encounter, panel_squat
from solver.panel.freesurface import (
    FreeSurfaceMesh,
    FreeSurfaceOptions,
    free_surface_mesh,
    free_surface_panel_of,
    waterline,
)
from solver.panel.gdf import GdfFile, read_gdf, write_gdf
from solver.panel.influence import (
    AddedMass,
    ImageSystem,
    InfluenceMatrices,
    RigidBodySolution,
    influence_matrices,
    rigid_body_added_mass,
)
from solver.panel.layer import layer_green_function, layer_influence
from solver.panel.mesh import (
    RIGID_BODY_DOFS,
    PanelMesh,
    SectionContours,
    hull_mesh,
    mesh_from_stl,
    section_contours,
)
from solver.panel.motions import (
    MotionResponse,
    RigidBody,
    hydrostatic_stiffness,
    solve_motions,
    waterplane_moments,
)
from solver.panel.problems import (
    EigenfunctionCondition,
    MeshPlan,
    WaveBand,
    WaveSolution,
    estimate_memory_bytes,
    free_surface_condition,
    haskind_excitation,
    incident_gradient,
    incident_potential,
    plan_wave_meshes,
    radiation_condition_operator,
    solve_wave_problems,
    solve_waves,
    wave_elevation,
)

__all__ = [
    "WAVE_CASES", "SetupCorrections", "ShipCase", "ShipPlacement", "WaveCase", "place_ship",
    "setup_matrices", "wave_case", "wave_case_names",
    "FreeSurfaceMesh", "FreeSurfaceOptions", "free_surface_mesh", "free_surface_panel_of",
    "waterline", "EigenfunctionCondition", "MeshPlan", "WaveBand", "WaveSolution",
    "estimate_memory_bytes", "free_surface_condition", "haskind_excitation",
    "incident_gradient", "incident_potential", "plan_wave_meshes",
    "radiation_condition_operator", "solve_wave_problems", "solve_waves", "wave_elevation",
    "RIGID_BODY_DOFS", "AddedMass", "GdfFile", "ImageSystem", "InfluenceMatrices", "MeshDensity",
    "MotionResponse", "PanelMesh", "RigidBody", "RigidBodySolution", "SectionContours",
    "WaveCoefficients", "bottom_mounted_cylinder_mesh", "box_mesh", "hemisphere_mesh",
    "hull_mesh", "hydrostatic_stiffness", "influence_matrices", "layer_green_function",
    "layer_influence", "mesh_from_stl", "panel_encounter", "panel_squat", "read_gdf",
    "rigid_body_added_mass", "section_contours", "solve_motions", "sphere_mesh",
    "spheroid_mesh", "vertical_cylinder_mesh", "waterplane_moments", "wigley_mesh", "write_gdf",
]
