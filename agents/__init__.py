"""Baseline agents and training glue for heligym (stable-baselines3 adapter; controllers next).

``heligym`` never imports this package; it imports ``heligym``.
"""
