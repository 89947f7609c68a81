"""External conformance: glshade against PyTorch3D's own sphere-shading reference images
(``python -m glshade.conformance``).
"""
