"""glshade's pytest plugin: stored baselines for pixel-diff tests (README "Use glshade in your
tests").

Installed with glshade as the ``pytest11`` entry point ``glshade`` (:mod:`glshade.testing.plugin`);
it adds options and fixtures only, so it does nothing until a test asks for its fixtures:

* ``glshade_snapshot.assert_match(frame_or_array, name=None, **tolerance)`` compares with the
  baseline ``<test folder>/__baselines__/<module>/<test>[-<name>].png`` (RGBA: coverage in
  alpha) within a :class:`glshade.Tolerance`;
* ``glshade_renderer`` (session scope): ``render(scene_or_path, shading="phong", size=None,
  dtype=None, **options) -> Frame`` on the backend ``--glshade-backend`` picks (one EGL context
  per size); 8-bit frames for PNG baselines, float for ``.npy`` ones or ``dtype="float32"``;
* ``pytest --glshade-update`` writes missing or changed baselines; ``--glshade-artifacts DIR``
  and ``--glshade-summary html`` say where failure pictures and the summary page of every
  comparison go; unused baselines are listed at the end of a run and ``--glshade-prune``
  deletes them; ini ``glshade_tolerance`` sets the suite's tolerance and
  ``--glshade-metrics rms,psnr,flip`` adds figures beside the levels (docs/snapshots.md).
"""
