"""pytester drives a consumer's suite in a temporary folder (tests of the pytest plugin)."""
pytest_plugins = ["pytester"]
