"""isl-act: Indian Sign Language video → orientation histograms → a registered classifier
→ a lookup table picks the HOAP-2 motion.

`config` (the fields, presets and protocol order), `scenario` (`run`, `SCENARIO`), `data`
(synthetic signer videos, their motion, `read`: what the protocols work on; the videos
of `hri data isl-video` and `hri classify`), `protocols/` (one module a protocol:
held-out performer, held-out illumination, the flow and bin comparisons, the robot),
`evaluation` (what the protocols share: held-out splits, cells, tables, figures), `model`
(the model a config trains; the default model), `lookup` (gesture → action, shipped as
`actions.toml`), `gestures` (the vocabulary, light enough for the console's parsers).
"""
