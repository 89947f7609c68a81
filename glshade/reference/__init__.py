"""The float64 NumPy reference backend: a rasterizer that follows llvmpipe's rules and a
shader that runs the NumPy twins of the lighting model.  Never imports the GL backend.
"""
