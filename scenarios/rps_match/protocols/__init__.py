"""rps-match's protocols, one module each, in run order: `recognition` (Table 1),
`interference` (Table 2 and the updating module), `occlusion`, `leap_eval`, `rl`
(Table 3, Figs. 8–9), `fairplay`, `roshambo` (real Myo data) and `robot` (the uHand).
Each holds `PROTOCOL`, registered in `scenarios.protocols`; what they share is in
`scenarios.rps_match.shared`, the data they read in `scenarios.rps_match.run_data`.
"""
