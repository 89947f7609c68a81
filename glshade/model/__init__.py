"""The scene model: frozen, validated dataclasses of pure data (no GL, no files).

Scene, Camera, the three lights, Material, Mesh; generated meshes (primitives), material
presets, the field validators and the error types every layer raises.
"""
