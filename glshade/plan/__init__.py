"""The plan both backends follow: what a frame needs, decided once, in float64.

The variant key and its ``#define`` prelude, the per-frame draw plan (light, frustum and face
culling, ``shading="auto"``), lights and materials packed as arrays, camera and model
transforms, and the Gouraud-enough rule.
"""
