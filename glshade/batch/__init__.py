"""Batch rendering: JSON Lines manifests, sweeps, the local and Dask engines, workers and the
resumable output store.
"""
