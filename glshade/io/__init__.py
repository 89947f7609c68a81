"""Files in and out: scene files (TOML/JSON schema, mesh building), mesh files through trimesh,
and the output-path rules of the commands.
"""
