"""The ``glshade`` command: argument parsing and one module per command that needs more than
a few lines.
"""
