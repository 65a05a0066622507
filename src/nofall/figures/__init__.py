"""Figures, one module per figure family, all drawn in the one style of ``nofall.figures.style``.

Modules build ``matplotlib.figure.Figure`` objects directly (no pyplot state, Agg-safe in worker
processes) and save PDF + PNG atomically through ``style.save``. Importing this package does not import
matplotlib; the figure modules do, through ``style``, which selects the Agg backend once for all.
"""
