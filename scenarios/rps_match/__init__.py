"""rps-match: AdaRL-MDF — Leap + Myo fusion, the updating module, Q-learning / Sarsa, fair
play against a league and recorded people, and a uHand that plays rock-paper-scissors.

`config` (fields, the `vision`/`emg`/`fusion`/`agent`/`responder` components, aliases,
presets, what the specs build), `scenario` (`run`, `SCENARIO`), `run_data` (what a run
reads, the run's generator), `protocols/` (one module per protocol: recognition,
interference, occlusion, leap-eval, rl, fairplay, roshambo, robot) with `shared` (their
base class and the trainings they share), `responders`
and `rl` (the paper's learners, which answer a seen gesture: Table 3), `agents` (the
registry of fair-play agents) with `agent_base`, `predictors`, `markov`, `iocaine`,
`q_player`, `adversary` (the modelling adversary), `humans` (recorded people, `replay`),
`fairplay` and `fairplay_stage` (the league and the people tables), `recognition`
(Tables 1–2), `env` (`hri/RPSMatch-v0`), `roshambo` (real Myo data), `player`, `robot`,
`robot_rounds` and `sensor_round` (the uHand and the person's own sensors), `session`
(the TUI's Play game) and `recordings` (`hri data rps`).
"""
