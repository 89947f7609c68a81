"""Benchmarks: ``python -m glshade.bench`` (speed, with the raw-moderngl floor) and
``python -m glshade.bench.accuracy`` (the accuracy sweep).
"""
