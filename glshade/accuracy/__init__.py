"""Run time against error: the float64 ray-cast ground truth, the accuracy sweep and its
analysis, tables, plots and report, and :func:`glshade.advise`.
"""
