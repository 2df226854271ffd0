"""The bottom layer: row maths (``rows``), direction sampling (``sampling``), the counter-based
random numbers and the table of every random decision (``rng``), and units (``units``).

Nothing here imports any other part of daylum.
"""
