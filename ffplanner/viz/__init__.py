"""Seeing plans: figures (:mod:`.figures`, :mod:`.refine_figure`, :mod:`.tracking_figures`),
meshcat playback (:mod:`.viewer`) and CSV export (:mod:`.export`).
"""
