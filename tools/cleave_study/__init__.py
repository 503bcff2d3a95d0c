"""cleave_study: compare the model with measurements, find the missing physical effect, calibrate.

Modules: study (manifests, study files), effects (the catalogue, potentials/effects/*.yaml), runner
(cleave runs: variables, cache, pool, progress), extract (observables, the same for measured and simulated
curves; built on cleave_post.observables), objective (the error), optimize (bounded Levenberg-Marquardt),
workflow (compare, diagnose, calibrate), report and plots, synth (synthetic measurements), cli (the entry
point of `cleave compare|diagnose|calibrate`). Documentation: docs/study.md, docs/howto_effect.md.
"""
__version__ = "0.1.0"
