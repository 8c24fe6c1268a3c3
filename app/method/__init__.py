"""The compensation method (METHOD sections 3-9): pure numerics over batches of trajectories.

Nothing here imports the web, the database or the jobs (tests/core/test_purity.py). Long
functions accept progress(fraction 0..1, message) and should_cancel() -> bool (progress.py);
cancelling raises CancelledError. User errors raise app.errors.InputError naming field, value
and what is allowed. Angles are degrees, speeds m/s, heights m above the launcher.

Public API (stable: the jobs, the API and the CLI call these):

  analyse_vehicle(vehicle, *, t_e_s=None, firing_azimuth_deg=None, atmosphere=None,
                  progress=None, should_cancel=None) -> VehicleAnalysis(nominal, sensitivity, shape)
  vehicle_nominal(vehicle, *, t_e_s=None, firing_azimuth_deg=None, atmosphere=None) -> Nominal
  nominal_flight(vehicle, t_e_s, *, elevation_deg=None, azimuth_deg=None, atmosphere=None) -> Nominal
  sensitivity_analysis(vehicle, *, t_e_s=None, n_altitudes=48, threshold=None, n_layers=None,
                       gust_speed_m_s=None, elevation_deg=None, azimuth_deg=None, atmosphere=None,
                       progress=None, should_cancel=None) -> Sensitivity
      .gust_altitude_m, .s, .s_envelope, .h_e_m, .t_e_s, .layers (Layers), .s_at(h), .share_below(h)
  fixed_altitude_layers(sensitivity, boundaries_m) -> Layers (w_k = S(b_k) - S(b_k+1))
  DesignShape.from_vehicle(vehicle, h_e_m) ; weigh_layers(layer_winds, layers, shape,
      sensitivity=None) / weigh_profile(profile, layers, shape) -> WeightedWind
      (.speed_m_s, .from_deg, .layers [LayerContribution], .flags, .to_dict(unit))
  layer_profile(layer_winds, layers=None) -> WindProfile (stepped: layer winds flown directly)
  read_runs_csv(path) -> Runs ; build_paper_table(vehicle=None, *, runs=None, nominal=None,
      t_e_s=None, direction_step_deg=5, refine_tol_deg=0.1, atmosphere=None, progress=None,
      should_cancel=None) -> CompensationTable
  build_exact_table(vehicle, *, speeds_m_s=None, direction_step_deg=5, tol_deg=0.01,
      refine_tol_deg=0.1, start="paper", t_e_s=None, firing_azimuth_deg=None, atmosphere=None,
      max_iterations=15, progress=None, should_cancel=None) -> CompensationTable
  CompensationTable.lookup(speed_m_s, from_deg, firing_azimuth_deg=None) -> Setting
      (.launcher_elevation_deg, .launcher_azimuth_deg, .flags); .lookup_many(...) vectorised;
      .to_json() / CompensationTable.from_json(text); .unsolved_points()
  paper_figures(runs, nominal) -> dict: the note's curves (its Figures 5-11) through the runs
  compare_tables(a, b, *, direction_step_deg=1) -> TableComparison
  direct_solve(vehicle, wind_profile, nominal, *, start_elevation_deg=None,
      start_azimuth_deg=None, atmosphere=None, tol_deg=0.01, max_iterations=15, progress=None,
      should_cancel=None) -> DirectSolution
  check_setting(vehicle, elevation_deg, azimuth_deg, winds, nominal, *, atmosphere=None)
      -> CheckResult (delta_gamma_p_deg, delta_azimuth_deg, ...; batched)
  dispersion_angle_setting(vehicle, winds, nominal) / check_older_method(vehicle, winds, nominal)
      the older method (compensation equal and opposite to the deviations at the nominal)
"""

from app.method.analysis import VehicleAnalysis, analyse_vehicle, design_cut_m, vehicle_nominal
from app.method.check import CheckResult, check_older_method, check_setting, dispersion_angle_setting
from app.method.compare import TableComparison, compare_tables
from app.method.direct import DirectSolution, direct_solve
from app.method.exact_table import build_exact_table
from app.method.nominal import Nominal, nominal_flight
from app.method.paper_figures import paper_figures
from app.method.paper_table import (
    PaperCurves,
    Runs,
    build_paper_table,
    read_runs_csv,
    runs_from_text,
    simulate_runs,
)
from app.method.progress import CancelFn, CancelledError, ProgressFn
from app.method.sensitivity import Layers, Sensitivity, fixed_altitude_layers, sensitivity_analysis
from app.method.table import FLAG_TEXT, STATUS_NAMES, CompensationTable, Setting, TableRow
from app.method.weighting import (
    DesignShape,
    LayerContribution,
    WeightedWind,
    layer_profile,
    weigh_layers,
    weigh_profile,
)

__all__ = [
    "FLAG_TEXT",
    "STATUS_NAMES",
    "CancelFn",
    "CancelledError",
    "CheckResult",
    "CompensationTable",
    "DesignShape",
    "DirectSolution",
    "LayerContribution",
    "Layers",
    "Nominal",
    "PaperCurves",
    "ProgressFn",
    "Runs",
    "Sensitivity",
    "Setting",
    "TableComparison",
    "TableRow",
    "VehicleAnalysis",
    "WeightedWind",
    "analyse_vehicle",
    "build_exact_table",
    "build_paper_table",
    "check_older_method",
    "check_setting",
    "compare_tables",
    "design_cut_m",
    "direct_solve",
    "dispersion_angle_setting",
    "fixed_altitude_layers",
    "layer_profile",
    "nominal_flight",
    "paper_figures",
    "read_runs_csv",
    "runs_from_text",
    "sensitivity_analysis",
    "simulate_runs",
    "vehicle_nominal",
    "weigh_layers",
    "weigh_profile",
]
