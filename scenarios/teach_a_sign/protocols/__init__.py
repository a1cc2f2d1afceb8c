"""teach-a-sign's evaluation protocols, one module each, registered in `scenarios.protocols`.

loco (the paper's Tables 1-2), strict, performer, strict-unseen, cross-session, episodes
and bound; what they share is in `scenarios.teach_a_sign.folds`.
"""
