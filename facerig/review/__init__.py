"""Looking at results: the renderer (one EGL context, MikkTSpace tangents, float maps,
studio lights or an HDR environment, fixed to the camera or the head), turntables and their movies, still views, shading of flat maps,
contact sheets, the review page and its check in headless Chromium.

May import, of facerig: ``engine`` and everything below it (``errors``, ``maps``, ``io``,
``curves``, ``rig``). Heavy libraries (pyrender, trimesh, matplotlib) are imported inside
the functions that need them.
"""
