"""The numerical-stability suite: hostile inputs on both backends (``python -m glshade.stress``).
"""
