"""`glshade stress | advise | brdf` hand their arguments (help included) to the module."""
import pytest

from glshade.cli import main as cli


@pytest.mark.parametrize("name,usage", [("stress", "usage: glshade stress"),
                                        ("advise", "usage: glshade advise"),
                                        ("brdf", "usage: glshade brdf")])
def test_help_reaches_the_tool(capsys, name, usage):
    with pytest.raises(SystemExit) as info:
        cli.main([name, "--help"])
    assert info.value.code == 0
    assert capsys.readouterr().out.startswith(usage)


def test_stress_runs_selected_cases_and_reports(capsys):
    assert cli.main(["stress", "shininess 0"]) == 0
    out = capsys.readouterr().out
    assert "| shininess 0 | phong |" in out and "passed, 0 failed" in out
