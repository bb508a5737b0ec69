"""Experiments on the model: trim, linearization, gust-response and Monte-Carlo studies, plots.

Imports the physics and wind layers only; never the environments or the gymnasium registry.
"""
