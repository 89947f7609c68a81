"""Side-by-side panels: Gouraud | Phong | difference, the specular models, and ``make demo``.
"""
