"""Calibrating the impact model to measurements: ``racketopt fit MEASUREMENTS.yaml``.

A measurement file (YAML, see the README section "Calibrating to measurements") names the
model (formulation, contact law, fixed parameter values), the parameters to fit (bounds,
start, multi-start) and the measurements, each with its uncertainty ``sigma``: natural
frequencies [Hz], time series (CSV: a signal proportional to the rod's angular acceleration
or to the shaft's bending moment, with an optional unknown scale and time shift), contact
time [s], rebound speed [m/s] or apparent coefficient of restitution e_A, total racket mass [kg].

The fit is the weighted least-squares problem ``min over q 1/2 sum_i r_i(q)^2`` with
``r_i = (measured_i - model_i(q)) / sigma_i``: one NLP in CasADi with the CVODES integration
nested inside, solved by IPOPT from several seeded starting points.

Modules, in the order of a fit:

- :mod:`.measurements` — what a measurement file holds (frozen data);
- :mod:`.loading` — reading the YAML file; :mod:`.records` — its CSV records, within the limits;
- :mod:`.residuals` — the residuals as CasADi functions (:class:`ResidualModel`);
- :mod:`.nlp` — the least-squares NLP (:class:`FitNLP`), its starts;
- :mod:`.fitting` — :func:`fit`: multi-start with rounds of frequency matching;
- :mod:`.uncertainty` — covariance and identifiability;
- :mod:`.results` — :class:`FitResult`, the independent check of the estimate;
- :mod:`.checks` — whether the model reproduces each measurement, and the fit's status;
- :mod:`.outputs` — the files and the summary text; :mod:`.template` — the fitted config's data;
- :mod:`.synthetic` — synthetic records with known answers.

A file with ``model.kind: frame`` is the frame model's own fit, in bench units (docs/frame.md,
section 7): :mod:`.frame_measurements` (its data), :mod:`.frame_loading` (reading it),
:mod:`.frame_fit` (the model values and scipy's ``least_squares``), :mod:`.frame_results` (the
estimates, standard errors, identifiability and the check), :mod:`.frame_outputs` (the same files).
"""

from .fitting import MAX_ROUNDS, STATIONARY, fit, run_start
from .loading import load_measurements, loads_measurements
from .measurements import (FITTABLE, HESSIANS, IMPACT_KINDS, N_MODES, QUANTITIES, FitParameter, FitSettings,
                           Frequency, ImpactQuantity, MeasurementSet, TimeSeries, TotalMass)
from .records import read_signal_csv
from .nlp import FitNLP, gauss_newton_step_ratio, nuisance_start, starting_points
from .outputs import fitted_config, report_markdown, summary_table, write_outputs
from .residuals import (ResidualModel, SeriesGrid, SimulationRequests, first_release_expr, hermite,
                        impact_signal, interpolation_expr, series_grid)
from .results import FitResult, StartOutcome, VerifiedSeries, assemble, verify_estimate
from .synthetic import synthetic_measurements
from .template import config_data
from .uncertainty import Uncertainty, covariance, identifiability

__all__ = ["FITTABLE", "HESSIANS", "IMPACT_KINDS", "MAX_ROUNDS", "N_MODES", "QUANTITIES", "STATIONARY", "FitNLP",
           "FitParameter", "FitResult", "FitSettings", "Frequency", "ImpactQuantity", "MeasurementSet",
           "ResidualModel", "SeriesGrid", "SimulationRequests", "StartOutcome", "TimeSeries", "TotalMass",
           "Uncertainty", "VerifiedSeries", "assemble", "config_data", "covariance", "first_release_expr", "fit",
           "fitted_config", "gauss_newton_step_ratio", "hermite", "identifiability", "impact_signal",
           "interpolation_expr", "load_measurements", "loads_measurements", "nuisance_start", "read_signal_csv",
           "report_markdown", "run_start", "series_grid", "starting_points", "summary_table",
           "synthetic_measurements", "verify_estimate", "write_outputs"]
