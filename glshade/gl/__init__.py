"""The GL backend: EGL context, render target, program cache, mesh uploads, the Renderer.

The only subpackage that imports moderngl, and only when a context is made.
"""
