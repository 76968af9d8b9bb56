"""Looking at results: the renderer (its GL context from :mod:`facerig.gl`, MikkTSpace
tangents, float maps, studio lights or an HDR environment, fixed to the camera or the head),
turntables as a frame source and sinks (PNG sequence, movies, contact sheet), still views,
pictures of flat maps, contact sheets, the review page and its check in headless Chromium.

May import, of facerig: ``engine`` and everything below it (``errors``, ``maps``, ``io``,
``curves``, ``rig``), and ``gl``. Heavy libraries (pyrender, trimesh, matplotlib) are imported
inside the functions that need them.
"""
