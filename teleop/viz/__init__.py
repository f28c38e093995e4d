"""Seeing a run: the meshcat scene of both arms, live view, replay, one-file animation, plots.

Modules: ``scene`` (:class:`TeleopScene`), ``arm_nodes`` (one arm's shapes and placements),
``meshes`` (light binary meshes), ``camera`` (framing both arms), ``trails``, ``static_window``
(a serverless meshcat window that writes one HTML page), ``animation`` (a run as a meshcat
animation: ``teleop replay --html``, Jupyter), ``replay`` (scenes of scenarios, live view,
replays), ``browser`` (headless Chromium over DevTools), ``robot_display``, ``plots``. See
docs/viewer.md.
"""
