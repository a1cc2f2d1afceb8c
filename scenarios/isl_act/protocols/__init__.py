"""isl-act's protocols, one module each, in run order: `held_out_performer` (the accuracy
table and main metrics), `held_out_illumination`, `flow_comparison` (Farneback vs block
matching), `bin_comparison` (18 vs 36 bins) and `robot` (the model HOAP-2 acts on, and
the demo). Each holds `PROTOCOL`, registered in `scenarios.protocols`; what they share is
in `scenarios.isl_act.evaluation`, the data they read in `scenarios.isl_act.data`.
"""
